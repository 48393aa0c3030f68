# DQN for one group, used as robot.* and sensors.* (conf/config.yaml). Its defaults are written once,
# in cppomdp_rl/learners/dqn.py:DQNConfig (the schema Hydra fills); strategies and the budgets' presets (conf/learner/tuned/) change
# them, and any key can be overridden: robot.lr=3e-4 sensors.width=16.
