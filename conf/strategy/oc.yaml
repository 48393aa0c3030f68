# OC benchmark: the whole map every slot (no bottleneck); only the robot learns.
name: oc
channel: oracle
learn_sensors: false
sender: silent
