# @package _global_
# PQN for the robot (learner@robot=pqn, learners/pqn.py: Q(λ) returns on each collector batch, no
# replay buffer, no target network; an alternative to the paper's DQN, reported apart) with
# LayerNorm, as its paper pairs them, on OC and CC muling at Table II's collector shape (256 grids ×
# 16 slots per batch: 2 passes of 4 minibatches of 1 024) on 20 000 robot episodes, 3 seeds, 10 000
# test episodes each, a greedy test of 1 000 episodes after every 2 500. The DQN it is compared
# with: +study=learner_options (CC muling, the same budget) and +study=fast_path (OC muling).
#   python -m cppomdp_rl -m +study=pqn hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/pqn/ and docs/results/pqn.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: pqn
  run: ${experiment}_pqn_s${seed}
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 20000
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
robot:
  layer_norm: true
hydra:
  sweeper:
    params:
      +experiment: cc_muling,oc_muling
      seed: 0,1,2
      learner@robot: pqn
