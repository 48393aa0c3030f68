# @package _global_
# K_p and η on the learned channels: CJCC and DJCC debris over K_p ∈ {2, 5, 10} × η ∈ {0, 0.5, 1, 2},
# at the laptop budget (24 runs, seed 0). One command, two runs at a time:
#   python -m cppomdp_rl -m +study=kp_eta hydra/launcher=local_parallel
# Results: experiments/results/kp_eta/ and docs/results/kp_eta.md (cppomdp_rl/study.py).
defaults:
  - override /budget: laptop
study:
  name: kp_eta
  run: ${experiment}_Kp${env.K_p}_eta${env.eta}_s${seed}
threads: 1          # two runs at a time on two cores (docs/performance.md, "Threads")
progress: false
hydra:
  sweep:
    dir: ${study.runs_dir}/${study.name}
    subdir: ${study.run}
  sweeper:
    params:
      +experiment: cjcc_debris,djcc_debris
      env.K_p: 2,5,10
      env.eta: 0,0.5,1,2
  callbacks:
    study:
      _target_: cppomdp_rl.study.StudyCallback
