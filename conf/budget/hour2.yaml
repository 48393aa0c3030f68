# @package _global_
# `make reproduce` (+study=reproduce_hour2): the ten settings on a 2-core CPU (85 min, over its one-hour
# aim) with a learner that learns partial-information muling from few episodes. Table II's collector shape
# (256 grids x 16 slots per batch) as budget=hour, and
# - the robot: the dueling head at replay ratio 2 (conf/learner/tuned/hour2_robot.yaml) on 8 000
#   episodes a phase; the sensors: budget=hour's learner (replay ratio 4) on 1 750;
# - one round, then a final robot phase of 3 000 episodes: that robot starts trained and adapts to
#   the learned sensors.
# The study adds the count of targets left to the robot's observation (env.targets_left_in_obs, a
# departure: docs/fidelity.md). The paper's DQN in the same hour: budget=hour, unchanged.
defaults:
  - /learner/tuned@robot: hour2_robot
  - /learner/tuned@sensors: hour
  - _self_
budget:
  name: hour2
  robot_episodes: 8000
  sensor_episodes: 1750
  final_robot_episodes: 3000
  n_rounds: 1
  n_test: 10000
  planner_n_test: 1000  # the planner's row, per run
  num_envs: 256
  frames_per_env: 16
  checkpoint_every: 1000
  eval_envs: 1000
