# @package _global_
# LayerNorm on the trunk's features and in the head.
study:
  run: ${experiment}_layer_norm_s${seed}
robot:
  layer_norm: true
