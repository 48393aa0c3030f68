# @package _global_
defaults:
  - override /strategy: cc
  - override /scenario: muling
study:
  run: cc_aoi5
env:
  aoi_cap: 5
