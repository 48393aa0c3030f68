# @package _global_
# OC: the oracle planner, weak drift
robot: oracle
sender: silent
env:
  channel: oracle
  drift_power: 32
study:
  variant: oc_oracle
  information: OC
