# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_upb16
robot:
  updates_per_batch: 16
