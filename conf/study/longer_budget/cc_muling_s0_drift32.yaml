# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_muling_s0_drift32
budget:
  planner_n_test: 200
env:
  drift_power: 32.0
