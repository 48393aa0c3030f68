# @package _global_
# SB3 DQN, trained in the world of reproduce/oc_muling_s<train_seed> for its 1 500 episodes
run_dir: experiments/results/reproduce/oc_muling_s${train_seed}
robot: sb3_dqn
study:
  variant: oc_sb3_dqn_s${train_seed}
  information: OC, SB3 DQN (oc_muling_s${train_seed}'s world and episodes)
