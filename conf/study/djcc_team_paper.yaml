# @package _global_
# The djcc_team study's most talkative variant at the laptop budget, QMIX buoys exploring as ALOHA
# does (conf/study/djcc_team/qmix_aloha.yaml), at Table II's budget (conf/budget/paper.yaml: 100 000
# robot and 500 000 sensor episodes per phase, 2 rounds, N_test 10 000), DJCC debris. Against the
# paper_budget study's djcc_debris runs (independent buoys, the paper's exploration). Hours on one
# core: its training folder outside the work tree, e.g.
#   python -m cppomdp_rl -m +study=djcc_team_paper study.runs_dir=$HOME/runs
# and other seeds with `seed=1` (or 2). A stopped run goes on elsewhere as paper_budget's do
# (`python -m cppomdp_rl.cli.report --study djcc_team_paper --pack-from $HOME/runs --exact`).
# Results: experiments/results/djcc_team_paper/ and docs/results/djcc_team_paper.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: djcc_team_paper
hydra:
  sweeper:
    params:
      +experiment: djcc_debris
      seed: 0
      +study/djcc_team: qmix_aloha
