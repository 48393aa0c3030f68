# @package _global_
# Independent buoys, each credited with the team window return minus the same window with it silent.
sensors:
  credit: difference
