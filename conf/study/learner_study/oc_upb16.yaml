# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_upb16
robot:
  updates_per_batch: 16
