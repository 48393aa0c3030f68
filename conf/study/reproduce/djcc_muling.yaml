# @package _global_
# DJCC on muling, as `+experiment=djcc_muling`.
defaults:
  - /experiment: djcc_muling
