# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_upb16_s1
robot:
  updates_per_batch: 16
seed: 1
