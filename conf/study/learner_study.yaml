# @package _global_
# Learner and reward choices at short budgets, on OC and CC muling (docs/findings.md): one
# variant file per run in conf/study/learner_study/, 2 000 test episodes each.
#   python -m cppomdp_rl -m +study=learner_study hydra/launcher=local_parallel
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: learner_study
budget:
  n_test: 2000
hydra:
  sweeper:
    params:
      +study/learner_study: glob(*)
