# @package _global_
# RC on muling: python -m cppomdp_rl +experiment=rc_muling
defaults:
  - override /strategy: rc
  - override /scenario: muling
