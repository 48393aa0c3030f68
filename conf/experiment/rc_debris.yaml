# @package _global_
# RC on debris: python -m cppomdp_rl +experiment=rc_debris
defaults:
  - override /strategy: rc
  - override /scenario: debris
