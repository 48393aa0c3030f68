# @package _global_
# OC on muling: python -m cppomdp_rl +experiment=oc_muling
defaults:
  - override /strategy: oc
  - override /scenario: muling
