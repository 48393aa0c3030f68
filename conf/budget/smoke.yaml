# @package _global_
# Seconds: for tests and a first look. Learns nothing worth reporting.
budget:
  name: smoke
  robot_episodes: 16
  sensor_episodes: 16
  n_rounds: 1
  n_test: 16
  num_envs: 8
  frames_per_env: 8
  checkpoint_every: 8
  eval_envs: 8
robot: {batch_size: 32, updates_per_batch: 1, warmup: 64, buffer_size: 4096}
sensors: {batch_size: 32, updates_per_batch: 1, warmup: 64, buffer_size: 4096}
