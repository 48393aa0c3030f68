# @package _global_
# The default: one experiment in about 10 minutes on a 2-core CPU, for the slowest setting (DJCC);
# measured: cjcc_muling 5 min 44 s, djcc_muling ~11 min (README).
budget:
  name: fast
  robot_episodes: 1500
  sensor_episodes: 750
  n_rounds: 2
  n_test: 2000
  num_envs: 32
  frames_per_env: 8
  checkpoint_every: 500
  eval_envs: 500
