# @package _global_
# DJCC debris, eta = 0.5.
defaults:
  - override /strategy: djcc
  - override /scenario: debris
env:
  eta: 0.5
