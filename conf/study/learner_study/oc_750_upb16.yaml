# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_750_upb16
budget:
  robot_episodes: 750
robot:
  updates_per_batch: 16
