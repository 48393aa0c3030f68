# RC benchmark: a uniformly random block; only the robot learns.
name: rc
channel: centralized
learn_sensors: false
sender: random
