# @package _global_
# CC: the belief planner
robot: belief
sender: closest
env:
  channel: centralized
study:
  variant: cc
  information: CC
