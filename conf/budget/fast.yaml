# @package _global_
# The default: one experiment in about 10 minutes on a 2-core laptop CPU (measured: README).
budget:
  name: fast
  robot_episodes: 2500
  sensor_episodes: 1250
  n_rounds: 2
  n_test: 2000
  num_envs: 32
  frames_per_env: 8
  checkpoint_every: 500
  eval_envs: 500
