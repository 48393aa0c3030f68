# @package _global_
# Replay sampled by TD error (alpha 0.6, beta 0.4).
study:
  run: ${experiment}_prioritized_s${seed}
robot:
  prioritized: true
