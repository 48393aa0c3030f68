# @package _global_
# CJCC on muling, as `+experiment=cjcc_muling`.
defaults:
  - /experiment: cjcc_muling
