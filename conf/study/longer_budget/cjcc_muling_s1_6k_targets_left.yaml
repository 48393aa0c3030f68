# @package _global_
defaults:
  - override /strategy: cjcc
  - override /scenario: muling
study:
  run: cjcc_muling_s1_6k_targets_left
budget:
  robot_episodes: 6000
  sensor_episodes: 3000
env:
  targets_left_in_obs: true
seed: 1
