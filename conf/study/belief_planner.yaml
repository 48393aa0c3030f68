# @package _global_
# What each channel's information is worth without any learning: the belief planner (plans on the
# robot's own view, cppomdp_rl/planners/belief.py) and the oracle planner (true map) with every
# benchmark's information, the learned senders of the reproduction's CJCC runs, and no sender at
# all, on both tasks; each heuristic also under a weak drift (env.drift_power=32: openings and
# targets move about one cell per coordinate), a reading of the drift the paper leaves open.
# An evaluation study (no training), one command:
#   python -m cppomdp_rl.cli.evaluate -m +study=belief_planner [hydra/launcher=local_parallel]
# Rows: experiments/results/belief_planner/rows/, table: results.json there and
# docs/results/belief_planner.md (cppomdp_rl/studies/evaluation_study.py).
study:
  name: belief_planner
  kind: evaluation
n_test: 5000
num_envs: 1000
seed: 7
threads: 1
hydra:
  sweep:
    dir: multirun/${study.name}
    subdir: ${hydra.job.num}
  sweeper:
    params:
      +study/belief_planner: oc_oracle,oc,cc,rc,aloha,fov,cjcc_s0,cjcc_s1,cjcc_s2,oc_oracle_drift32,oc_drift32,cc_drift32,rc_drift32,aloha_drift32,fov_drift32
      env.task: debris,muling
  callbacks:
    study:
      _target_: cppomdp_rl.studies.evaluation_study.EvaluationStudyCallback
