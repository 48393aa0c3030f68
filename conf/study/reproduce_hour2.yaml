# @package _global_
# `make reproduce`: the paper's ten settings (85 min on two cores: its PROVENANCE.md) with budget=hour2
# (the dueling robot at replay ratio 2 on more episodes, a short final robot phase: conf/budget/hour2.yaml)
# and the count of targets left in the robot's observation (env.targets_left_in_obs, a departure:
# docs/fidelity.md; debris has no targets, so its observation is unchanged), N_test 10 000 each:
# CJCC and DJCC at 3 seeds, the benchmarks (OC, CC, RC: only the robot learns) at seed 0. Two
# commands, two runs at a time:
#   python -m cppomdp_rl -m +study=reproduce_hour2 hydra/launcher=local_parallel
#   python -m cppomdp_rl -m +study=reproduce_hour2 hydra/launcher=local_parallel \
#     '+study/reproduce=oc_muling,oc_debris,cc_muling,cc_debris,rc_muling,rc_debris' seed=0
# The variant files are the reproduction's (conf/study/reproduce/); the table and Figs. 5-8 come
# from cppomdp_rl/studies/reproduction.py. Results: experiments/results/reproduce_hour2/ and
# docs/results/reproduce_hour2.md. The paper's DQN in the same hour: +study=reproduce_hour.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: hour2
study:
  name: reproduce_hour2
  run: ${experiment}_s${seed}
  summary: cppomdp_rl.studies.reproduction:summarize
  keep_policies: false  # results only (docs/results_policy.md)
env:
  targets_left_in_obs: true
hydra:
  sweeper:
    params:  # the longest first
      +study/reproduce: djcc_muling,cjcc_muling,djcc_debris,cjcc_debris
      seed: 0,1,2
