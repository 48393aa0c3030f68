# @package _global_
# The ten settings at Table II's budget (conf/budget/paper.yaml: 100 000 robot and 500 000 sensor
# episodes per phase, 2 rounds, N_test 10 000), seed 0, the reproduction's variant files
# (conf/study/reproduce/). A JCC setting takes hours on one core: one run per core (threads=1), its
# training folder outside the work tree, e.g.
#   python -m cppomdp_rl -m +study=paper_budget +study/reproduce=cjcc_muling study.runs_dir=$HOME/runs
# and seeds 1 and 2 of the learned settings with `+study/reproduce=<setting> seed=1` (or 2). A run
# stopped on one machine goes on on another: `python -m cppomdp_rl.cli.report --study paper_budget
# --pack-from $HOME/runs --exact`, commit experiments/stopped/, run the same command there.
# Results: experiments/results/paper_budget/ and docs/results/paper_budget.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: paper_budget
  run: ${experiment}_s${seed}
  summary: cppomdp_rl.studies.reproduction:summarize
hydra:
  sweeper:
    params:
      +study/reproduce: cjcc_muling,cjcc_debris,djcc_muling,djcc_debris,oc_muling,oc_debris,cc_muling,cc_debris,rc_muling,rc_debris
      seed: 0
