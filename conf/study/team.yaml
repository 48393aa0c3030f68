# @package _global_
# Several robots (docs/model.md, "Several robots"): muling with four targets, one robot or a team of
# two on the same channel, OC / CJCC / CC / NC (no communication), at Table II's collector shape on
# 10 000 robot episodes per phase (CJCC: one round, 10 000 + 10 000 robot and 20 000 sensor
# episodes), 3 seeds, 10 000 test episodes each. The robots see the count of targets left
# (env.targets_left_in_obs: a team's robot cannot otherwise know its teammates' visits) and use the
# dueling head (+study=counted_muling); both are departures from the paper's robot.
#   python -m cppomdp_rl -m +study=team hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/team/ and docs/results/team.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: team
  run: ${experiment}_s${seed}
  keep_policies: false  # results only (docs/results_policy.md)
budget:
  robot_episodes: 10000
  sensor_episodes: 20000
  n_rounds: 1
  checkpoint_every: 2500
  curve_n_test: 1000
  planner_n_test: 1000
env:
  n_targets: 4
  targets_left_in_obs: true
robot:
  dueling: true
hydra:
  sweeper:
    params:
      +experiment: oc_muling,cc_muling,nc_muling,cjcc_muling
      env.n_robots: 2,1
      seed: 0,1,2
