# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_muling_s1_12k
budget:
  robot_episodes: 12000
seed: 1
