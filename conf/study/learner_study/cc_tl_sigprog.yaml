# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_tl_sigprog
env:
  sigma_schedule: "progress"
  targets_left_in_obs: true
