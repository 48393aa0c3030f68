# @package _global_
# rr4 with ε ending at 0.02 instead of 0.1 after its anneal over the first 20 % of the phase: the
# replay then holds fewer random moves, and training plays closer to the greedy test.
study:
  run: ${experiment}_dueling_rr4_eps02_s${seed}
robot:
  updates_per_batch: 128
  eps_end: 0.02
