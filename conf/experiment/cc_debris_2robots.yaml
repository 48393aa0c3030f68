# @package _global_
# CC on debris with two robots crossing to the vessel (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=cc_debris_2robots
defaults:
  - override /strategy: cc
  - override /scenario: debris
env:
  n_robots: 2
