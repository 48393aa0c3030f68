# @package _global_
# field of view only: the belief planner
robot: belief
sender: silent
env:
  channel: distributed
study:
  variant: fov
  information: field of view only
