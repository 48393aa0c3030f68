# @package _global_
# rr4_eps02_lr_decay with a distributional head (C51: 51 atoms on [-5, 15], robot.atoms; its loss
# picks the next action with the online network, so double_dqn is on). Dueling per atom.
study:
  run: ${experiment}_dueling_rr4_eps02_lr_decay_c51_s${seed}
robot:
  updates_per_batch: 128
  eps_end: 0.02
  lr_end: 1.0e-4
  atoms: 51
  double_dqn: true
