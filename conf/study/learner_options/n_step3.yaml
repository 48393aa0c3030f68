# @package _global_
# Three-step TD targets.
study:
  run: ${experiment}_n_step3_s${seed}
robot:
  n_steps: 3
