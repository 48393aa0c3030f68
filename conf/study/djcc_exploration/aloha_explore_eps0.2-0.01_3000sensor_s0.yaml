# @package _global_
defaults:
  - override /strategy: djcc
  - override /scenario: debris
study:
  run: aloha_explore_eps0.2-0.01_3000sensor_s0
budget:
  sensor_episodes: 3000
sensors:
  eps_end: 0.01
  eps_init: 0.2
  explore_probs: [0.8889, 0.1111]
