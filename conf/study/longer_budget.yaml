# @package _global_
# Muling at longer budgets than the laptop's (docs/findings.md): 6 000 to 12 000 episodes per phase,
# one variant file per run in conf/study/longer_budget/, 2 000 test episodes each.
#   python -m cppomdp_rl -m +study=longer_budget hydra/launcher=local_parallel
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: longer_budget
budget:
  n_test: 2000
  planner_n_test: 100
hydra:
  sweeper:
    params:
      +study/longer_budget: glob(*)
