# @package _global_
# The buoys' joint value mixed by VDN (a sum) from their own utilities, fitted to the team reward.
# Exploring as ALOHA does: a random action transmits w.p. 1/9, ε from 0.2 to 0.01 (djcc_exploration).
study:
  run: ${experiment}_${sensors.learner}_${sensors.credit}_aloha_s${seed}
sensors:
  learner: vdn
  explore_probs: [0.8889, 0.1111]
  eps_init: 0.2
  eps_end: 0.01
