# @package _global_
# DJCC round 1 (ALOHA): the belief planner
robot: belief
sender: aloha
env:
  channel: distributed
study:
  variant: aloha
  information: DJCC round 1 (ALOHA)
