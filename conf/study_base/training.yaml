# @package _global_
# What every training study shares (a study's own file lists it first in its defaults and may
# override any key): one torch thread per run, so that two runs share two cores
# (docs/performance.md, "Threads"); no progress bar, a line per 5 % of a phase instead; one folder per
# run, <study.runs_dir>/<study.name>/<study.run>; the callback that keeps finished runs, skips them
# when the sweep is started again and writes the study's page (cppomdp_rl/studies/training_study.py).
threads: 1
progress: false
hydra:
  sweep:
    dir: ${study.runs_dir}/${study.name}
    subdir: ${study.run}
  callbacks:
    study:
      _target_: cppomdp_rl.studies.training_study.StudyCallback
