# @package _global_
# rr4_eps02 with the learning rate falling linearly from 1e-3 to 1e-4 over the phase
# (robot.lr_end): late gradient steps move the network less, so its greedy policy settles.
study:
  run: ${experiment}_dueling_rr4_eps02_lr_decay_s${seed}
robot:
  updates_per_batch: 128
  eps_end: 0.02
  lr_end: 1.0e-4
