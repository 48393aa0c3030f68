# @package _global_
# The buoys' joint value mixed by QMIX (monotonic, from the global state) from their own utilities, fitted to the team reward.
sensors:
  learner: qmix
