# Seconds: for tests and a first look. Learns nothing worth reporting.
name: smoke
robot_episodes: 24
sensor_episodes: 16
n_rounds: 1
n_test: 32
num_envs: 8
frames_per_env: 8
checkpoint_every: 16
eval_envs: 16
