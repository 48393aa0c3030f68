# @package _global_
# +study=reproduce: all ten settings on a 2-core CPU, the laptop shape (docs/findings.md). One round
# (robot with the predetermined sender, then sensors, then the final robot phase), N_test = 10 000.
defaults:
  - /learner/tuned@robot: short_robot     # the learner settings this budget needs (conf/learner/tuned/)
  - /learner/tuned@sensors: laptop_sensors
  - _self_
budget:
  name: laptop
  robot_episodes: 1500
  sensor_episodes: 750
  n_rounds: 1
  n_test: 10000
  planner_n_test: 1000  # the planner's row, per run; the reproduction's OC runs of seed 0: 10 000
  num_envs: 32
  frames_per_env: 8
  checkpoint_every: 500
  eval_envs: 1000
