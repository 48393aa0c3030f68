# @package _global_
# Learning from the belief planner's demonstrations (robot.demo_planner; DQfD, a departure from the
# paper's DQN, reported apart): CC and RC muling, where at Table II's budget the learned robot trails
# the belief planner on the same information, at Table II's collector shape and learner on 20 000
# robot episodes (the baseline: +study=learner_options), 1 000 planner episodes per robot phase,
# with and without DQfD's pre-training on them (conf/study/demonstrations/), 3 seeds, 10 000 test
# episodes each, a greedy test of 1 000 episodes after every 2 500.
#   python -m cppomdp_rl -m +study=demonstrations hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/demonstrations/ and docs/results/demonstrations.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: demonstrations
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 20000
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
hydra:
  sweeper:
    params:
      +experiment: cc_muling,rc_muling
      seed: 0,1,2
      +study/demonstrations: belief,belief_pretrained
