# @package _global_
# rr4_eps02 with double DQN's target (the online network picks the next move, the target network
# values it): over-estimation grows with the gradient steps taken per collected slot.
study:
  run: ${experiment}_dueling_rr4_eps02_double_s${seed}
robot:
  updates_per_batch: 128
  eps_end: 0.02
  double_dqn: true
