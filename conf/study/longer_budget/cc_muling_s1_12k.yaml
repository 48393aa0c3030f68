# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_muling_s1_12k
budget:
  robot_episodes: 12000
seed: 1
