# @package _global_
# The robot's sample-efficiency options (learners/dqn.py; README, "Sample-efficiency options"), one at
# a time and together, on CC muling (partial information: at Table II's budget the learned robot
# trails the belief planner on the same information), at Table II's collector shape and replay
# ratio on 20 000 robot episodes (where OC muling already reaches Table II's median,
# +study=fast_path), 3 seeds, 10 000 test episodes each; one variant file per option in
# conf/study/learner_options/. A greedy test of 1 000 episodes after every 2 500 (budget.curve_n_test)
# gives N_step and success against episodes and against training time.
#   python -m cppomdp_rl -m +study=learner_options hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/learner_options/ and docs/results/learner_options.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: learner_options
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 20000
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
hydra:
  sweeper:
    params:
      +experiment: cc_muling
      seed: 0,1,2
      +study/learner_options: baseline,prioritized,dueling,layer_norm,n_step3,double,combined
