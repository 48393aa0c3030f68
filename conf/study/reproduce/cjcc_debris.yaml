# @package _global_
# CJCC on debris, as `+experiment=cjcc_debris`.
defaults:
  - /experiment: cjcc_debris
