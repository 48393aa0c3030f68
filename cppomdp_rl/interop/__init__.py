"""The CP-POMDP for stacks other than TorchRL (optional: `pip install -e .[interop]`).

- `RobotEnv` (gymnasium_env.py): a Gymnasium env for the robot alone, one grid, the sensor side
  fixed to a named heuristic sender or a finished run's;
- `CPPOMDPVecEnv` (sb3_vec_env.py): a Stable-Baselines3 `VecEnv` over B grids in one step call;
- `CPPOMDPParallelEnv` (pettingzoo_env.py): a PettingZoo `ParallelEnv` with the robot and each
  sensor as agents;
- sb3_reference.py: Stable-Baselines3's DQN and sb3-contrib's QR-DQN trained in a benchmark run's
  world, as an outside reference for this project's DQN (`cli.evaluate robot=sb3_dqn`).

Each is a thin adapter over `CPPOMDPEnv`: its spaces come from the env's TorchRL specs, and the
trajectories are the batched env's own (the tests compare them). Nothing here is imported with
the package: the stacks are optional.
"""

SB3_ROBOTS = ("sb3_dqn", "sb3_qrdqn")  # the outside references a run's robot can be compared with
