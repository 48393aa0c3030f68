# @package _global_
# NC on muling (no communication): python -m cppomdp_rl +experiment=nc_muling
defaults:
  - override /strategy: nc
  - override /scenario: muling
