# @package _global_
# OC on debris with two robots crossing to the vessel (docs/model.md, "Several robots"):
#   python -m cppomdp_rl +experiment=oc_debris_2robots
defaults:
  - override /strategy: oc
  - override /scenario: debris
env:
  n_robots: 2
