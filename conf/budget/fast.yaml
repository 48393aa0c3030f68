# @package _global_
# The default (`make run`): one experiment in minutes on a 2-core CPU. Same learner choices as
# budget=laptop (see there and docs/fidelity.md), two rounds, 2 000 test episodes.
defaults:
  - /learner/tuned@robot: short_robot     # the learner settings this budget needs (conf/learner/tuned/)
  - /learner/tuned@sensors: fast_sensors
  - _self_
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
