# @package _global_
# As sending, with the robots' VDN on their summed reward: a message that helps a teammate pays its sender.
study:
  run: ${experiment}_vdn_s${seed}
env:
  robots_send: learned
robot:
  learner: vdn
