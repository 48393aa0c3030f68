# @package _global_
# rr4_eps02_lr_decay with the head re-drawn every 10 000 gradient steps (robot.reset_every; about
# three resets in 25 000 episodes at this replay ratio), the convolutions and the replay buffer kept.
study:
  run: ${experiment}_dueling_rr4_eps02_lr_decay_reset_s${seed}
robot:
  updates_per_batch: 128
  eps_end: 0.02
  lr_end: 1.0e-4
  reset_every: 10000
