# CC benchmark (networked control): the block closest to the robot; only the robot learns.
name: cc
