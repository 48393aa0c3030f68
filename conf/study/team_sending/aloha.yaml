# @package _global_
# Each robot broadcasts its view with probability 1/2 at every communication slot (ALOHA).
study:
  run: ${experiment}_s${seed}
env:
  robots_send: aloha
  robot_send_p: 0.5
