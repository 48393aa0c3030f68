# @package _global_
# DJCC: 9 buoys on a collision channel, each learning transmit/silent for its own block.
# Round 1 robot phase: every buoy transmits with probability 1/G (SPEC).
# Nine buoy networks cost ~9x the robot's per gradient step: fewer steps per batch.
strategy:
  name: djcc
sensors:
  updates_per_batch: 2
