# @package _global_
# OC: the belief planner
robot: belief
sender: silent
env:
  channel: oracle
study:
  variant: oc
  information: OC
