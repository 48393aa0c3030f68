# @package _global_
# field of view only: the belief planner, weak drift
robot: belief
sender: silent
env:
  channel: distributed
  drift_power: 32
study:
  variant: fov
  information: field of view only
