# @package _global_
# Seconds: for tests and a first look. Learns nothing worth reporting.
defaults:
  - /learner/tuned@robot: smoke     # the learner settings this budget needs (conf/learner/tuned/)
  - /learner/tuned@sensors: smoke
  - _self_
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
