# @package _global_
# CC: the belief planner, weak drift
robot: belief
sender: closest
env:
  channel: centralized
  drift_power: 32
study:
  variant: cc
  information: CC
