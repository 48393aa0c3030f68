# @package _global_
# RC on muling with two robots and four targets (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=rc_muling_2robots
defaults:
  - override /strategy: rc
  - override /scenario: muling
env:
  n_robots: 2
  n_targets: 4  # any robot may visit any target
