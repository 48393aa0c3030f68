# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_muling_s0_12k
budget:
  robot_episodes: 12000
