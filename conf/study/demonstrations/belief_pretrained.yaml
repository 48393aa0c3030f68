# @package _global_
# The belief planner's demonstrations with DQfD's pre-training: 2 000 gradient steps on them alone
# before the robot plays, and a larger share and weight of the large-margin loss.
study:
  run: ${experiment}_belief_demos_pretrained_s${seed}
robot:
  demo_planner: belief
  demo_pretrain_steps: 2000
  demo_share: 0.5
  demo_weight: 2.0
