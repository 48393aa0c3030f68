# @package _global_
# oc_muling at budget=paper_fast with fewer, larger gradient steps at the same replay ratio: 4 x 1 024
# samples per 4 096-slot batch instead of 32 x 128, lr unchanged (conf/study/fast_path.yaml).
defaults:
  - /experiment: oc_muling
  - override /budget: paper_fast
study:
  run: oc_muling_large_batch_s${seed}
budget:
  robot_episodes: 20000
  checkpoint_every: 5000
robot:
  batch_size: 1024
  updates_per_batch: 4
