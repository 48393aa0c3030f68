# @package _global_
# The dueling head: Q = V + A - mean(A).
study:
  run: ${experiment}_dueling_s${seed}
robot:
  dueling: true
