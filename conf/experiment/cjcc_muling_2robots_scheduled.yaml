# @package _global_
# CJCC on muling with two robots and four targets, each block addressed to one robot: the one out on
# the mission nearest it, picked by a central scheduler (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=cjcc_muling_2robots_scheduled
defaults:
  - override /strategy: cjcc
  - override /scenario: muling
env:
  n_robots: 2
  n_targets: 4  # any robot may visit any target
  delivery: scheduled
