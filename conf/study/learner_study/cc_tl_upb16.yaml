# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_tl_upb16
env:
  targets_left_in_obs: true
robot:
  updates_per_batch: 16
