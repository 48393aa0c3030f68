# @package _global_
# More gradient steps per episode for the counted muling robots: CC and RC muling with the count of
# targets left (env.targets_left_in_obs=true, a departure: docs/fidelity.md) and the dueling head,
# +study=counted_muling's 25 000 robot episodes at Table II's collector shape, with 2x or 4x its
# replay ratio (64 or 128 gradient steps of 128 samples per 4 096-slot batch instead of 32). The
# target is the belief planner's success on the same information (CC 88.6 %, RC 83.9 %;
# +study=belief_planner) within 25 000 episodes. One variant file per learner setting in
# conf/study/counted_replay/; 3 seeds, 10 000 test episodes each, a greedy test of 1 000 episodes
# after every 2 500. The sweep trains the replay ratios (rr4, rr2):
#   python -m cppomdp_rl -m +study=counted_replay hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# and the RC robot's further settings (rr4_eps02*: ε to 0.02, double DQN, a falling learning rate, C51,
# periodic resets of the head) by name:
#   python -m cppomdp_rl -m +study=counted_replay hydra/launcher=local_parallel study.runs_dir=$HOME/runs \
#     +experiment=rc_muling +study/counted_replay=rr4_eps02_lr_decay seed=0,1,2
# Results: experiments/results/counted_replay/ and docs/results/counted_replay.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: counted_replay  # each variant names its runs (study.run)
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 25000
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
env:
  targets_left_in_obs: true
robot:
  dueling: true
hydra:
  sweeper:
    params:
      +experiment: cc_muling,rc_muling
      +study/counted_replay: rr4,rr2
      seed: 0,1,2
