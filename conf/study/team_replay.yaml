# @package _global_
# The team study (+study=team) at four times its replay ratio: 128 gradient steps of 128 samples per
# 4 096-slot batch instead of 32 (robot.updates_per_batch=128, as +study=counted_replay, where it
# took the counted CC muling robot from 78 % to 90 % success on 25 000 episodes). Everything else
# is the team study's: muling with four targets, one robot or a team of two, OC / CC / NC, 10 000
# robot episodes at Table II's collector shape, the count of targets left and the dueling head,
# 3 seeds, 10 000 test episodes each.
#   python -m cppomdp_rl -m +study=team_replay hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/team_replay/ and docs/results/team_replay.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: team_replay
  run: ${experiment}_rr4_s${seed}
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 10000
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
env:
  n_targets: 4
  targets_left_in_obs: true
robot:
  dueling: true
  updates_per_batch: 128
hydra:
  sweeper:
    params:
      +experiment: oc_muling,cc_muling,nc_muling
      env.n_robots: 2,1
      seed: 0,1,2
