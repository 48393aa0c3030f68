# @package _global_
# CC and RC muling at Table II's budget (conf/budget/paper.yaml) with the count of targets left in
# the robot's observation (env.targets_left_in_obs=true: 1 + targets left written into the vessel's
# cell; a departure from the specification's observation, off by default). Against the
# paper_budget study's cc_muling / rc_muling runs of the same seeds, which lack the count: does it
# close the gap to the paper's partial-information success? 16-22 min on one core each, e.g.
#   python -m cppomdp_rl -m +study=paper_targets_left study.runs_dir=$HOME/runs
# Results: experiments/results/paper_targets_left/ and docs/results/paper_targets_left.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: paper_targets_left
  run: ${experiment}_s${seed}
env:
  targets_left_in_obs: true
hydra:
  sweeper:
    params:
      +study/reproduce: cc_muling,rc_muling
      seed: 0,1
