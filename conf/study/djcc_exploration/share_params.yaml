# @package _global_
defaults:
  - override /strategy: djcc
  - override /scenario: debris
study:
  run: share_params
sensors:
  share_params: true
