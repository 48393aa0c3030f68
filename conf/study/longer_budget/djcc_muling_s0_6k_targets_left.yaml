# @package _global_
defaults:
  - override /strategy: djcc
  - override /scenario: muling
study:
  run: djcc_muling_s0_6k_targets_left
budget:
  robot_episodes: 6000
  sensor_episodes: 3000
env:
  targets_left_in_obs: true
