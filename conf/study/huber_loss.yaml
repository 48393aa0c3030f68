# @package _global_
# What the Huber loss costs this project's DQN: the reproduction's OC muling (the laptop budget:
# 1 500 robot episodes) with robot.loss_function=smooth_l1 (Huber, δ = 1: Stable-Baselines3's DQN
# loss) instead of L2, 3 seeds, 10 000 test episodes each; beside +study=sb3_reference, where SB3's
# DQN trails this project's on the same runs' worlds.
#   python -m cppomdp_rl -m +study=huber_loss hydra/launcher=local_parallel
# Results: experiments/results/huber_loss/ and docs/results/huber_loss.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: huber_loss
  run: ${experiment}_smooth_l1_s${seed}
  keep_policies: false  # results only (docs/results_policy.md)
robot:
  loss_function: smooth_l1
budget:
  planner_n_test: 1000
hydra:
  sweeper:
    params:
      +experiment: oc_muling
      seed: 0,1,2
