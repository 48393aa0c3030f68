# @package _global_
# RC: the belief planner
robot: belief
sender: random
env:
  channel: centralized
study:
  variant: rc
  information: RC
