# @package _global_
# RC on debris with two robots crossing to the vessel (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=rc_debris_2robots
defaults:
  - override /strategy: rc
  - override /scenario: debris
env:
  n_robots: 2
