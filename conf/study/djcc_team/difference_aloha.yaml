# @package _global_
# Independent buoys, each credited with the team window return minus the same window with it silent.
# Exploring as ALOHA does: a random action transmits w.p. 1/9, ε from 0.2 to 0.01 (djcc_exploration).
study:
  run: ${experiment}_${sensors.learner}_${sensors.credit}_aloha_s${seed}
sensors:
  credit: difference
  explore_probs: [0.8889, 0.1111]
  eps_init: 0.2
  eps_end: 0.01
