# @package _global_
# The committed run itself (reproduce/cc_muling_s<train_seed>), re-evaluated on its own test grids
run_dir: experiments/results/reproduce/cc_muling_s${train_seed}
study:
  variant: cc_ours_s${train_seed}
  information: CC, this project's DQN (cc_muling_s${train_seed})
