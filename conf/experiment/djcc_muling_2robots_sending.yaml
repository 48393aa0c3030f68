# @package _global_
# DJCC on muling with two robots and four targets, and robots that send (docs/model.md, "Robots that
# send"): each robot also learns when to broadcast its own view (a send bit beside its move), on the buoys' collision channel (the buoys learn as in DJCC).
#   python -m cppomdp_rl +experiment=djcc_muling_2robots_sending
defaults:
  - override /strategy: djcc
  - override /scenario: muling
env:
  n_robots: 2
  n_targets: 4  # any robot may visit any target
  robots_send: learned
