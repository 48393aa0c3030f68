# @package _global_
# Table II: N_train^l = 100 000, N_train^g = 500 000, N_round = 2, N_test = 10 000: episode counts
# and rounds exactly. The learner settings are this project's (docs: fidelity table), chosen by
# measurement on OC muling (docs/fidelity.md, docs/findings.md):
# - 256 grids × 16 slots per collector batch (4 096 robot slots; the fused step's sweet spot);
# - replay ratio 1 for the robot (32 gradient steps × 128 samples per 4 096-slot batch): at
#   Table II's own 4 steps per batch the robot makes ~10 000 gradient steps in 100 000 episodes and
#   learns nothing;
# - lr 1e-3, not Table II's ζ = 1e-5 (a departure: 1e-5 with ~10^4-10^5 steps does not move);
# - ε from 0.9 to 0.1 over the first 20 % of each phase (20 000 robot episodes, as in the
#   measured OC / CC muling probes), then 0.1: annealed over all 100 000, the robot spends half the
#   phase near-random and its 100-slot failures make the phase ~3x longer;
# - width 32 and the retreat penalty, as in budget=laptop.
budget:
  name: paper
  robot_episodes: 100000
  sensor_episodes: 500000
  n_rounds: 2
  n_test: 10000
  num_envs: 256
  frames_per_env: 16
  checkpoint_every: 10000
  eval_envs: 1000
env:
  retreat_penalty: true
robot:
  width: 32
  updates_per_batch: 32
  eps_fraction: 0.2
sensors:
  width: 32
  eps_fraction: 0.2
  updates_per_batch: 8   # 4 096 decisions per batch: a decision is K_p slots of the frozen robot
