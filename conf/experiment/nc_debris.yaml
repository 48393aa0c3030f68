# @package _global_
# NC on debris (no communication): python -m cppomdp_rl +experiment=nc_debris
defaults:
  - override /strategy: nc
  - override /scenario: debris
