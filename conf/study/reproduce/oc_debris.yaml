# @package _global_
# OC on debris, as `+experiment=oc_debris`.
defaults:
  - /experiment: oc_debris
budget:
  # The table's oracle-planner row comes from seed 0, on N_test episodes (0); other seeds measure 1 000.
  planner_n_test: ${seed0_else:${seed},0,1000}
