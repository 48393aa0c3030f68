# @package _global_
defaults:
  - override /strategy: djcc
  - override /scenario: debris
study:
  run: eta0.25
env:
  eta: 0.25
