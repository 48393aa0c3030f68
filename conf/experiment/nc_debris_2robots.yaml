# @package _global_
# NC on debris with two robots crossing to the vessel (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=nc_debris_2robots
defaults:
  - override /strategy: nc
  - override /scenario: debris
env:
  n_robots: 2
