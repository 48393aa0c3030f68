# @package _global_
# What each of this project's departures from the paper is worth at Table II's budget
# (conf/budget/paper.yaml: 100 000 robot episodes, N_test 10 000): the benchmarks CC and RC debris
# and CC muling, with one departure reverted at a time (one variant file each in
# conf/study/departures/), all of them at once (+fidelity=literal) and none (the default), and χ on
# the executed move, an alternative reading. 3 seeds each. A benchmark run takes 0.5-1.5 h of one
# core, longer where the robot learns nothing (its episodes run to K):
#   python -m cppomdp_rl -m +study=departures hydra/launcher=local_parallel study.runs_dir=$HOME/runs +experiment=cc_debris
# Results: experiments/results/departures/ and docs/results/departures.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: departures  # each variant names its runs (study.run)
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  checkpoint_every: 10000
  curve_n_test: 1000
  planner_n_test: 1000
hydra:
  sweeper:
    params:
      +experiment: cc_debris,rc_debris,cc_muling
      +study/departures: default,no_retreat_penalty,rho1,width64,table1,lr1e-5,chi_executed,literal
      seed: 0,1,2
