# @package _global_
# The buoys' joint value mixed by QMIX (monotonic, from the global state) from their own utilities, fitted to the team reward.
study:
  run: ${experiment}_${sensors.learner}_${sensors.credit}_s${seed}
sensors:
  learner: qmix
