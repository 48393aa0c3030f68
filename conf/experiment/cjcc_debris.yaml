# @package _global_
# CJCC on debris: python -m cppomdp_rl +experiment=cjcc_debris
defaults:
  - override /strategy: cjcc
  - override /scenario: debris
