# @package _global_
# DJCC on debris: python -m cppomdp_rl +experiment=djcc_debris
defaults:
  - override /strategy: djcc
  - override /scenario: debris
