# @package _global_
# RC: the belief planner, weak drift
robot: belief
sender: random
env:
  channel: centralized
  drift_power: 32
study:
  variant: rc
  information: RC
