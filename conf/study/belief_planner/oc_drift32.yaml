# @package _global_
# OC: the belief planner, weak drift
robot: belief
sender: silent
env:
  channel: oracle
  drift_power: 32
study:
  variant: oc
  information: OC
