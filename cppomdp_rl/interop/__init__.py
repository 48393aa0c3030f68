"""The CP-POMDP for stacks other than TorchRL (optional: `pip install -e .[interop]`).

- `RobotEnv` (gymnasium_env.py): a Gymnasium env for the robot alone, one grid, the sensor side
  fixed to a named heuristic sender;
- `CPPOMDPVecEnv` (sb3_vec_env.py): a Stable-Baselines3 `VecEnv` over B grids in one step call;
- `CPPOMDPParallelEnv` (pettingzoo_env.py): a PettingZoo `ParallelEnv` with the robot and each
  sensor as agents.

Each is a thin adapter over `CPPOMDPEnv`: its spaces come from the env's TorchRL specs, and the
trajectories are the batched env's own (the tests compare them).
"""
