# @package _global_
# DJCC on debris with two robots crossing to the vessel (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=djcc_debris_2robots
defaults:
  - override /strategy: djcc
  - override /scenario: debris
env:
  n_robots: 2
