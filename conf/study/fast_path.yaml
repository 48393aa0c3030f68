# @package _global_
# The learning check of the fast training path (conf/budget/paper_fast.yaml) against Table II's
# (budget=paper): OC muling and CJCC debris at Table II's collector shape on the same 20 000 robot
# episodes (OC: one phase; CJCC: one round, 10 000 + 10 000 robot and 50 000 sensor episodes),
# 3 seeds, 10 000 test episodes each. One variant file per setting and budget in conf/study/fast_path/.
#   python -m cppomdp_rl -m +study=fast_path hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/fast_path/ and docs/results/fast_path.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
study:
  name: fast_path
budget:
  planner_n_test: 1000
hydra:
  sweeper:
    params:
      +study/fast_path: oc_muling_paper,oc_muling_paper_fast,oc_muling_large_batch,cjcc_debris_paper,cjcc_debris_paper_fast
      seed: 0,1,2
