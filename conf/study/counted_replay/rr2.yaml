# @package _global_
# Twice Table II's replay ratio: 64 gradient steps of 128 samples per 4 096-slot batch.
study:
  run: ${experiment}_dueling_rr2_s${seed}
robot:
  updates_per_batch: 64
