# CJCC: one central sensor, 9 block actions, learned jointly with the robot.
# Round 1 robot phase: the sensor follows CC (SPEC).
name: cjcc
