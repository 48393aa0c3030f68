# @package _global_
# OC on debris: python -m cppomdp_rl +experiment=oc_debris
defaults:
  - override /strategy: oc
  - override /scenario: debris
