# @package _global_
# χ judges the move that happened, not the attempted one (a blocked push toward a debris opening
# earns nothing: docs/model.md). An alternative reading, not a reverted departure.
study:
  run: ${experiment}_chi_executed_s${seed}
env:
  chi_move: executed
