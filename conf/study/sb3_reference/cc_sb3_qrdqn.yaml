# @package _global_
# sb3-contrib QR-DQN, trained in the world of reproduce/cc_muling_s<train_seed> for its 1 500 episodes
run_dir: experiments/results/reproduce/cc_muling_s${train_seed}
robot: sb3_qrdqn
study:
  variant: cc_sb3_qrdqn_s${train_seed}
  information: CC, sb3-contrib QR-DQN (cc_muling_s${train_seed}'s world and episodes)
