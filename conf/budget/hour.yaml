# @package _global_
# +study=reproduce_hour: the ten settings in about an hour on a 2-core CPU with the paper's DQN, on Table II's training path:
# budget=paper's collector shape (256 grids x 16 slots per batch) at replay ratio 4
# (conf/learner/tuned/hour.yaml), one round (robot with the predetermined sender, sensors, the final
# robot phase) of 3 500 / 1 750 episodes, N_test = 10 000.
# At 2 500 / 1 250 episodes the study's 18 runs took 39 min on two cores; at 3 500 / 1 750, 48 min
# (docs/findings.md, "How close does the paper's DQN come to the paper in an hour?"). `make reproduce`: budget=hour2.
defaults:
  - /learner/tuned@robot: hour     # the learner settings this budget needs (conf/learner/tuned/)
  - /learner/tuned@sensors: hour
  - _self_
budget:
  name: hour
  robot_episodes: 3500
  sensor_episodes: 1750
  n_rounds: 1
  n_test: 10000
  planner_n_test: 1000  # the planner's row, per run; the study's OC runs of seed 0: 10 000
  num_envs: 256
  frames_per_env: 16
  checkpoint_every: 1000
  eval_envs: 1000
