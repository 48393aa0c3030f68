# @package _global_
# The committed run itself (reproduce/oc_muling_s<train_seed>), re-evaluated on its own test grids
run_dir: experiments/results/reproduce/oc_muling_s${train_seed}
study:
  variant: oc_ours_s${train_seed}
  information: OC, this project's DQN (oc_muling_s${train_seed})
