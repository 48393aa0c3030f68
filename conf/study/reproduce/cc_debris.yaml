# @package _global_
# CC on debris, as `+experiment=cc_debris`.
defaults:
  - /experiment: cc_debris
