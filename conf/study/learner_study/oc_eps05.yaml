# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_eps05
robot:
  eps_end: 0.05
  eps_fraction: 0.5
