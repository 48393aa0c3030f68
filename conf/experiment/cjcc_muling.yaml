# @package _global_
# CJCC on muling: python -m cppomdp_rl +experiment=cjcc_muling
defaults:
  - override /strategy: cjcc
  - override /scenario: muling
