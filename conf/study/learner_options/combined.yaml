# @package _global_
# All of them together.
study:
  run: ${experiment}_combined_s${seed}
robot:
  prioritized: true
  dueling: true
  layer_norm: true
  n_steps: 3
  double_dqn: true
