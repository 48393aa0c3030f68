# The sensors' learner at budget=fast: width 32 as the robot's; the strategy's gradient steps
# (DJCC's nine buoy networks take fewer, conf/strategy/djcc.yaml).
width: 32
