# @package _global_
# Which target drift gives the paper's muling numbers? The five muling settings at Table II's budget
# (conf/budget/paper.yaml) under a weaker drift than the specification's reading
# (env.drift_power=2: a target moves ~3-4 cells per coordinate every K_p slots): drift_power=32,
# about one cell per coordinate, where the oracle planner reaches the paper's OC median, 22
# (docs/findings.md, "What does perfect knowledge of the current map buy?"). The reproduction's
# settings (+experiment=<strategy>_muling), 3 seeds, 10 000 test episodes each. A JCC setting takes
# hours of one core:
#   python -m cppomdp_rl -m +study=drift_calibration hydra/launcher=local_parallel study.runs_dir=$HOME/runs +experiment=oc_muling
# Results: experiments/results/drift_calibration/ and docs/results/drift_calibration.md, beside the
# default reading's +study=paper_budget.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: drift_calibration
  run: ${experiment}_s${seed}
  summary: cppomdp_rl.studies.reproduction:summarize
  keep_policies: false  # results only (docs/results_policy.md)
  # and no training curves: a JCC run's two 500 000-episode sensor phases take ~1 MB (the runs of the
  # benchmarks, kept first, have theirs: Fig. 5 draws those)
  keep_curves: false
budget:
  planner_n_test: ${seed0_else:${seed},0,1000}  # the oracle planner on N_test episodes at seed 0
env:
  drift_power: 32.0
hydra:
  sweeper:
    params:
      +experiment: oc_muling,cjcc_muling,djcc_muling,cc_muling,rc_muling
      seed: 0,1,2
