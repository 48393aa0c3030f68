# @package _global_
# The paper's reward: no −σ for a step back (docs/fidelity.md, "A step back costs sigma").
study:
  run: ${experiment}_no_retreat_penalty_s${seed}
env:
  retreat_penalty: false
