# @package _global_
# CC and RC muling with the count of targets left in the robot's observation
# (env.targets_left_in_obs=true, a departure: docs/fidelity.md) and the paper's DQN or the dueling
# head (the one learner option ahead of the baseline on every seed, +study=learner_options), at
# Table II's collector shape and replay ratio on 25 000 robot episodes: the issue's budget for
# matching the belief planner's success on the same information (CC 88.6 %, RC 83.9 %;
# +study=belief_planner), which also reads the count. 3 seeds, 10 000 test episodes each, a greedy
# test of 1 000 episodes after every 2 500.
#   python -m cppomdp_rl -m +study=counted_muling hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/counted_muling/ and docs/results/counted_muling.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: counted_muling
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 25000
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
env:
  targets_left_in_obs: true
hydra:
  sweeper:
    params:
      +experiment: cc_muling,rc_muling
      seed: 0,1,2
      +study/learner_options: dueling,baseline
