# @package _global_
# CC on debris: python -m cppomdp_rl +experiment=cc_debris
defaults:
  - override /strategy: cc
  - override /scenario: debris
