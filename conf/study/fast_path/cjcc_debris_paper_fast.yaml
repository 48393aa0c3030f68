# @package _global_
# cjcc_debris at budget=paper_fast, 20 000 robot episodes (conf/study/fast_path.yaml).
defaults:
  - /experiment: cjcc_debris
  - override /budget: paper_fast
study:
  run: cjcc_debris_paper_fast_s${seed}
budget:
  robot_episodes: 10000   # per robot phase: 20 000 in the run
  sensor_episodes: 50000
  n_rounds: 1
  checkpoint_every: 5000
