# @package _global_
# Table II: N_train^l = 100 000, N_train^g = 500 000, N_round = 2, N_test = 10 000, ζ = 1e-5.
budget:
  name: paper
  robot_episodes: 100000
  sensor_episodes: 500000
  n_rounds: 2
  n_test: 10000
  num_envs: 256
  frames_per_env: 16
  checkpoint_every: 10000
  eval_envs: 1000
robot:
  lr: 1.0e-5
sensors:
  lr: 1.0e-5
