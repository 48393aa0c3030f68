# @package _global_
# The belief planner's demonstrations: the same information as the robot (its own observation).
study:
  run: ${experiment}_belief_demos_s${seed}
robot:
  demo_planner: belief
