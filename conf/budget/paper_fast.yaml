# @package _global_
# Table II's budget (conf/budget/paper.yaml: the same episode counts, rounds, test size, collector
# shape and learner) on the fast training path (docs/performance.md, "The fast path"): the
# Q-networks compiled (torch.compile) and bf16 where the CPU computes it natively (precision=auto;
# fp32 elsewhere). The learning check against budget=paper: +study=fast_path
# (docs/results/fast_path.md). Fewer, larger gradient steps (4 x 1 024 instead of 32 x 128 per batch)
# learned far less there and are not part of it.
defaults:
  - paper
  - _self_
budget:
  name: paper_fast
compile: true
precision: auto
