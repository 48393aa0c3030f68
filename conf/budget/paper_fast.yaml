# @package _global_
# Table II's budget (conf/budget/paper.yaml: the same episode counts, rounds, test size, collector
# shape and learner) on the fast training path (docs/performance.md, "The fast path"): the
# Q-networks compiled (torch.compile) and bf16 where the CPU computes it natively (precision=auto;
# fp32 elsewhere). The learning check against budget=paper: +study=fast_path
# (docs/results/fast_path.md): the same medians within 2 slots. On a CPU without native bf16 the
# compiled loop is 1.06-1.17x in the bench and real runs were not faster (docs/performance.md);
# fewer, larger gradient steps (4 x 1 024 instead of 32 x 128 per batch) learned far less there and
# are not part of it.
defaults:
  - paper
  - _self_
budget:
  name: paper_fast
compile: true
precision: auto
