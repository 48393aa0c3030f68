# @package _global_
# An outside reference for this project's DQN (cppomdp_rl/interop/sb3_reference.py): Stable-Baselines3's
# DQN and sb3-contrib's QR-DQN, each trained in the world of a committed benchmark run (the
# reproduction's OC and CC muling at the laptop budget, 3 seeds: its env, its sender, its 1 500 robot
# episodes, its network trunk and learner settings), then evaluated on that run's own 10 000 test
# grids beside the run's robot. An evaluation study, one command (needs `pip install -e .[interop]`):
#   python -m cppomdp_rl.cli.evaluate -m +study=sb3_reference [hydra/launcher=local_parallel]
# Rows: experiments/results/sb3_reference/rows/, table: results.json there and docs/results/sb3_reference.md.
study:
  name: sb3_reference
  kind: evaluation
n_test: 10000      # the reference runs' budget.n_test and budget.eval_envs: their own test grids
num_envs: 1000
run_test_grids: true
threads: 1
hydra:
  sweep:
    dir: multirun/${study.name}
    subdir: ${hydra.job.num}
  sweeper:
    params:
      +study/sb3_reference: oc_ours,oc_sb3_dqn,oc_sb3_qrdqn,cc_ours,cc_sb3_dqn,cc_sb3_qrdqn
      train_seed: 0,1,2
  callbacks:
    study:
      _target_: cppomdp_rl.studies.evaluation_study.EvaluationStudyCallback
