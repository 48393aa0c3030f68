# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_tl_drift32
env:
  drift_power: 32.0
  targets_left_in_obs: true
