# @package _global_
# Buoys that coordinate on the collision channel: DJCC debris and muling with the sensor group's
# centralised learners (VDN, QMIX on the team reward) and the difference credit, each with the
# paper's uniform ε-greedy exploration and with ALOHA-weighted exploration (variant files in
# conf/study/djcc_team/), 3 seeds, at the laptop budget with 10 000 test episodes (36 runs). The
# independent learners on SPEC's window reward, the paper's, are the committed reproduction's
# djcc_* runs (experiments/results/reproduce/).
#   python -m cppomdp_rl -m +study=djcc_team hydra/launcher=local_parallel
# Results: experiments/results/djcc_team/ and docs/results/djcc_team.md (cppomdp_rl/studies/training_study.py).
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: djcc_team
hydra:
  sweeper:
    params:
      +experiment: djcc_debris,djcc_muling
      seed: 0,1,2
      +study/djcc_team: vdn_aloha,qmix_aloha,difference_aloha,vdn,qmix,difference
