# @package _global_
# SB3 DQN, trained in the world of reproduce/cc_muling_s<train_seed> for its 1 500 episodes
run_dir: experiments/results/reproduce/cc_muling_s${train_seed}
robot: sb3_dqn
study:
  variant: cc_sb3_dqn_s${train_seed}
  information: CC, SB3 DQN (cc_muling_s${train_seed}'s world and episodes)
