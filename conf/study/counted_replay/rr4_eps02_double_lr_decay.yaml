# @package _global_
# rr4_eps02 with both double DQN's target and the learning rate falling from 1e-3 to 1e-4 over the phase.
study:
  run: ${experiment}_dueling_rr4_eps02_double_lr_decay_s${seed}
robot:
  updates_per_batch: 128
  eps_end: 0.02
  double_dqn: true
  lr_end: 1.0e-4
