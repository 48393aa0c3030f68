# @package _global_
# None reverted: the budget as it is (the reproduction's reading).
study:
  run: ${experiment}_default_s${seed}
