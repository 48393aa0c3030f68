# OC benchmark: the whole map every slot (no bottleneck); only the robot learns.
name: oc
