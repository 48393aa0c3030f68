# @package _global_
# Does joint training still pay over an imperfect link? CJCC, CC and RC on both tasks, over the
# ideal link, erasure p = 0.2 and 0.5, a bursty Gilbert-Elliott link with the mean loss of p = 0.2,
# each with delay 0 and 2 slots (48 runs, laptop budget, seed 0):
#   python -m cppomdp_rl -m +study=link hydra/launcher=local_parallel
# and a second seed of the debris half (muling fails on every link at this budget), kept beside it
# and pooled by the summary (cppomdp_rl/studies/link_study.py):
#   python -m cppomdp_rl -m +study=link '+experiment=cjcc_debris,cc_debris,rc_debris' seed=1
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: laptop
study:
  name: link
  run: ${experiment}_${env.link.model}_p${env.link.p}_d${env.link.delay}_s${seed}
  summary: cppomdp_rl.studies.link_study:summarize
hydra:
  sweeper:
    params:
      +experiment: cjcc_debris,cc_debris,rc_debris,cjcc_muling,cc_muling,rc_muling
      link: ideal,erasure,erasure_heavy,gilbert_elliott
      env.link.delay: 0,2
