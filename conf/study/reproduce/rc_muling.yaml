# @package _global_
# RC on muling, as `+experiment=rc_muling`.
defaults:
  - /experiment: rc_muling
