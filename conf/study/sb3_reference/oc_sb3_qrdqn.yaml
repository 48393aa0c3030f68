# @package _global_
# sb3-contrib QR-DQN, trained in the world of reproduce/oc_muling_s<train_seed> for its 1 500 episodes
run_dir: experiments/results/reproduce/oc_muling_s${train_seed}
robot: sb3_qrdqn
study:
  variant: oc_sb3_qrdqn_s${train_seed}
  information: OC, sb3-contrib QR-DQN (oc_muling_s${train_seed}'s world and episodes)
