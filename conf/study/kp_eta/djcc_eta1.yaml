# @package _global_
# DJCC debris, eta = 1.
defaults:
  - override /strategy: djcc
  - override /scenario: debris
env:
  eta: 1
