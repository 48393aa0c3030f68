# @package _global_
# DJCC round 1 (ALOHA): the belief planner, weak drift
robot: belief
sender: aloha
env:
  channel: distributed
  drift_power: 32
study:
  variant: aloha
  information: DJCC round 1 (ALOHA)
