# @package _global_
# The default: one experiment in about 10 minutes on a 2-core laptop CPU (measured: README).
budget:
  name: fast
  robot_episodes: 6000
  sensor_episodes: 3000
  n_rounds: 2
  n_test: 2000
  num_envs: 64
  frames_per_env: 16
  checkpoint_every: 2000
  eval_envs: 500
