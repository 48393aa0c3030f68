# @package _global_
# Table II: N_train^l = 100 000, N_train^g = 500 000, N_round = 2, N_test = 10 000: episode counts
# and rounds exactly, 256 grids × 16 slots per collector batch (4 096 robot slots; the fused
# step's sweet spot). The learner settings are this project's (conf/learner/tuned/paper_*.yaml;
# docs/fidelity.md).
defaults:
  - /learner/tuned@robot: paper_robot     # the learner settings this budget needs (conf/learner/tuned/)
  - /learner/tuned@sensors: paper_sensors
  - _self_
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
