# @package _global_
# Table II's final reward ρ = 1.0 instead of the text's 10.
study:
  run: ${experiment}_rho1_s${seed}
env:
  rho: 1.0
