# @package _global_
# The robots never send: the team study's NC team.
study:
  run: ${experiment}_s${seed}
env:
  robots_send: never
