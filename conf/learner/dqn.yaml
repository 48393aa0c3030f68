# Mirrors cppomdp_rl/learners/dqn.py:DQNConfig. Used for both groups: robot.* and sensors.*.
network: tiled     # Table I's widths, kernels that see every cell; table1 = SPEC literal (blind to 95 cells)
width: 64         # conv channels (Table I)
share_params: false
lr: 1.0e-3        # every budget; Table II's ζ = 1e-5 does not move in 10^4-10^5 steps (docs/fidelity.md)
gamma: 0.95
n_steps: 1        # robot: n-step TD targets (TorchRL MultiStep); 1 = the paper's DQN
double_dqn: false
loss_function: l2
batch_size: 128
buffer_size: 50000
updates_per_batch: 4   # 4 × 128 samples per 256-frame batch: replay ratio 2
warmup: 1000
target_update: soft
tau: 0.01
hard_update_period: 500
eps_init: 0.9
eps_end: 0.1
eps_fraction: 1.0  # ε reaches eps_end at the end of each phase; < 1 leaves a greedy tail
explore_probs: null  # probabilities of ε's random action; null = uniform (djcc: ALOHA-like)
max_grad_norm: 10.0
reset_between_rounds: false
clear_buffer_each_phase: true
