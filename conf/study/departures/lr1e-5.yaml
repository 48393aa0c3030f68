# @package _global_
# Table II's learning rate ζ = 1e-5 instead of 1e-3.
study:
  run: ${experiment}_lr1e-5_s${seed}
robot:
  lr: 1.0e-5
sensors:
  lr: 1.0e-5
