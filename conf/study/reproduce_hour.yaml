# @package _global_
# The paper's ten settings with the paper's DQN in about an hour on two cores, on Table II's training
# path (conf/budget/hour.yaml), N_test 10 000 each: CJCC and DJCC at 3 seeds, the benchmarks
# (OC, CC, RC: only the robot learns) at seed 0. Two commands, two runs at a time:
#   python -m cppomdp_rl -m +study=reproduce_hour hydra/launcher=local_parallel
#   python -m cppomdp_rl -m +study=reproduce_hour hydra/launcher=local_parallel \
#     '+study/reproduce=oc_muling,oc_debris,cc_muling,cc_debris,rc_muling,rc_debris' seed=0
# The variant files are the reproduction's (conf/study/reproduce/); the table and Figs. 5-8 come
# from cppomdp_rl/studies/reproduction.py. Results: experiments/results/reproduce_hour/ and
# docs/results/reproduce_hour.md. The laptop-shape reproduction stays as +study=reproduce.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: hour
study:
  name: reproduce_hour
  run: ${experiment}_s${seed}
  summary: cppomdp_rl.studies.reproduction:summarize
hydra:
  sweeper:
    params:  # the longest first
      +study/reproduce: djcc_muling,cjcc_muling,djcc_debris,cjcc_debris
      seed: 0,1,2
