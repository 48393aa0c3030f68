# @package _global_
# Independent buoys, each credited with the team window return minus the same window with it silent.
study:
  run: ${experiment}_${sensors.learner}_${sensors.credit}_s${seed}
sensors:
  credit: difference
