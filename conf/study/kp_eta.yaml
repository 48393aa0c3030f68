# @package _global_
# K_p and η on the learned channels: DJCC debris over K_p ∈ {2, 5, 10} × η ∈ {0, 0.5, 1, 2}, and
# CJCC debris over K_p (η acts only on collisions, which the centralized channel has none of), at
# the laptop budget (15 runs, seed 0; variant files in conf/study/kp_eta/). One command, two runs
# at a time:
#   python -m cppomdp_rl -m +study=kp_eta hydra/launcher=local_parallel
# Results: experiments/results/kp_eta/ and docs/results/kp_eta.md (cppomdp_rl/studies/training_study.py).
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: kp_eta
  run: ${experiment}_Kp${env.K_p}_eta${env.eta}_s${seed}
hydra:
  sweeper:
    params:
      +study/kp_eta: cjcc,djcc_eta0,djcc_eta0.5,djcc_eta1,djcc_eta2
      env.K_p: 2,5,10
