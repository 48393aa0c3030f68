# @package _global_
# Each robot learns a send bit beside its move, on its own reward (η for each collision it is in).
study:
  run: ${experiment}_s${seed}
env:
  robots_send: learned
