# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_ddqn
robot:
  double_dqn: true
