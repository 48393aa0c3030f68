# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_tl_n3
env:
  targets_left_in_obs: true
robot:
  n_steps: 3
