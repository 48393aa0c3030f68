# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_muling_s0_12k_targets_left
budget:
  robot_episodes: 12000
env:
  targets_left_in_obs: true
