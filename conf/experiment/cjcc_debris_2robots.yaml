# @package _global_
# CJCC on debris with two robots crossing to the vessel (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=cjcc_debris_2robots
defaults:
  - override /strategy: cjcc
  - override /scenario: debris
env:
  n_robots: 2
