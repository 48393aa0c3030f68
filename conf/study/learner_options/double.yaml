# @package _global_
# Double DQN targets.
study:
  run: ${experiment}_double_s${seed}
robot:
  double_dqn: true
