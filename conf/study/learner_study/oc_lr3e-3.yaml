# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_lr3e-3
robot:
  lr: 0.003
