# @package _global_
# oc_muling at budget=paper, 20 000 robot episodes (conf/study/fast_path.yaml).
defaults:
  - /experiment: oc_muling
  - override /budget: paper
study:
  run: oc_muling_paper_s${seed}
budget:
  robot_episodes: 20000
  checkpoint_every: 5000
