# @package _global_
defaults:
  - override /strategy: oc
  - override /scenario: muling
study:
  run: oc_drift32
env:
  drift_power: 32.0
