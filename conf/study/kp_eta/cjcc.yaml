# @package _global_
# CJCC debris: the centralized channel has no collisions, so eta changes nothing (a run at eta = 0
# and one at 0.5 gave the same policy and test episodes, byte for byte); one eta, 0, per K_p.
defaults:
  - override /strategy: cjcc
  - override /scenario: debris
env:
  eta: 0.0
