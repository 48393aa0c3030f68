# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_sigprog
env:
  sigma_schedule: "progress"
