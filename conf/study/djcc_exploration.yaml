# @package _global_
# Why the DJCC buoys fall silent, on DJCC debris (docs/findings.md): exploration, eta and shared
# parameters, one variant file per run in conf/study/djcc_exploration/, 2 000 test episodes each.
#   python -m cppomdp_rl -m +study=djcc_exploration hydra/launcher=local_parallel
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: djcc_exploration
budget:
  n_test: 2000
hydra:
  sweeper:
    params:
      +study/djcc_exploration: glob(*)
