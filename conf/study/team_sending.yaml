# @package _global_
# Robots that send (docs/model.md, "Robots that send"): a team of two on muling with four targets,
# on the collision channel with the buoys silent (NC), the robots silent too, sending by ALOHA
# (p = 0.5), or learning when to send (a send bit beside the move), each robot on its own reward or
# (sending_vdn) the robots' VDN on their summed reward. One variant file each in
# conf/study/team_sending/. The team study's budget and robot (10 000 robot episodes at Table II's
# collector shape, the count of targets left, dueling), 3 seeds, 10 000 test episodes each.
#   python -m cppomdp_rl -m +study=team_sending hydra/launcher=local_parallel study.runs_dir=$HOME/runs
# Results: experiments/results/team_sending/ and docs/results/team_sending.md.
defaults:
  - /study_base: training   # threads, progress, run folders, callback
  - override /budget: paper
study:
  name: team_sending  # each variant names its runs (study.run)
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
      +experiment: nc_muling_2robots
      +study/team_sending: silent,aloha,sending,sending_vdn
      seed: 0,1,2
