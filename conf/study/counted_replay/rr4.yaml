# @package _global_
# Four times Table II's replay ratio: 128 gradient steps of 128 samples per 4 096-slot batch.
study:
  run: ${experiment}_dueling_rr4_s${seed}
robot:
  updates_per_batch: 128
