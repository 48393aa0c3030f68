# RC benchmark: a uniformly random block; only the robot learns.
name: rc
