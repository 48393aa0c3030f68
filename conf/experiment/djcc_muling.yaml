# @package _global_
# DJCC on muling: python -m cppomdp_rl +experiment=djcc_muling
defaults:
  - override /strategy: djcc
  - override /scenario: muling
