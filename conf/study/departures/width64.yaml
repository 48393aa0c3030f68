# @package _global_
# Table I's 64 channels instead of 32.
study:
  run: ${experiment}_width64_s${seed}
robot:
  width: 64
sensors:
  width: 64
