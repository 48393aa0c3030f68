# @package _global_
# CC on muling: python -m cppomdp_rl +experiment=cc_muling
defaults:
  - override /strategy: cc
  - override /scenario: muling
