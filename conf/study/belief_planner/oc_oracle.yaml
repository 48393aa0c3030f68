# @package _global_
# OC: the oracle planner
robot: oracle
sender: silent
env:
  channel: oracle
study:
  variant: oc_oracle
  information: OC
