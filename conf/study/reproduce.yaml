# @package _global_
# The paper's ten settings (five strategies × two tasks) at the laptop budget, 3 seeds, N_test
# 10 000 each: the table and Figs. 5-8 (cppomdp_rl/studies/reproduction.py), one variant file per setting
# in conf/study/reproduce/. Two runs at a time (`make reproduce` runs reproduce_hour2 instead):
#   python -m cppomdp_rl -m +study=reproduce hydra/launcher=local_parallel
# One setting, one seed: add +study/reproduce=cjcc_muling seed=0. Table II's budget: +study=paper_budget.
# Results: experiments/results/reproduce/ and docs/results/reproduce.md (cppomdp_rl/studies/training_study.py).
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: reproduce
  run: ${experiment}_s${seed}
  summary: cppomdp_rl.studies.reproduction:summarize
hydra:
  sweeper:
    params:  # the learned channels first: they take longest
      +study/reproduce: cjcc_muling,cjcc_debris,djcc_muling,djcc_debris,oc_muling,oc_debris,cc_muling,cc_debris,rc_muling,rc_debris
      seed: 0,1,2
