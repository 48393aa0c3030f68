# @package _global_
# RC on debris, as `+experiment=rc_debris`.
defaults:
  - /experiment: rc_debris
