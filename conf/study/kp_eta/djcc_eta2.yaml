# @package _global_
# DJCC debris, eta = 2.
defaults:
  - override /strategy: djcc
  - override /scenario: debris
env:
  eta: 2
