# @package _global_
# The buoys' joint value mixed by VDN (a sum) from their own utilities, fitted to the team reward.
sensors:
  learner: vdn
