# @package _global_
# CC on muling, as `+experiment=cc_muling`.
defaults:
  - /experiment: cc_muling
