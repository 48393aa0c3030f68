# @package _global_
# DJCC on debris, as `+experiment=djcc_debris`.
defaults:
  - /experiment: djcc_debris
