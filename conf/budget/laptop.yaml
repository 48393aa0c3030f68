# @package _global_
# `make reproduce`: all ten settings on a 2-core CPU (docs/findings.md). One round
# (robot with the predetermined sender, then sensors, then the final robot phase), N_test = 10 000.
# Learner and reward choices for short budgets, each measured on OC muling, 1 500 episodes
# (docs/findings.md): conv width 32 (2.7x cheaper per step than Table I's 64) with 8 gradient steps per
# batch, and env.retreat_penalty, without which the robot learns to step toward a goal and back.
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
env:
  retreat_penalty: true
robot:
  width: 32
  updates_per_batch: 8
sensors:
  width: 32
  updates_per_batch: 16  # a sensor phase yields one transition per K_p slots: replay it more
