# @package _global_
# Learner and reward choices at short budgets, on OC and CC muling (docs/findings.md): one
# variant file per run in conf/study/learner_study/, 2 000 test episodes each.
#   python -m cppomdp_rl -m +study=learner_study hydra/launcher=local_parallel
defaults:
  - override /budget: laptop
study:
  name: learner_study
budget:
  n_test: 2000
threads: 1
progress: false
hydra:
  sweep:
    dir: ${study.runs_dir}/${study.name}
    subdir: ${study.run}
  sweeper:
    params:
      +study/learner_study: glob(*)
  callbacks:
    study:
      _target_: cppomdp_rl.study.StudyCallback
