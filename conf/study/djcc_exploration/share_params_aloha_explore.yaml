# @package _global_
defaults:
  - override /strategy: djcc
  - override /scenario: debris
study:
  run: share_params_aloha_explore
sensors:
  explore_probs: [0.8889, 0.1111]
  share_params: true
