# @package _global_
# Every departure reverted at once: +fidelity=literal (conf/fidelity/literal.yaml).
defaults:
  - /fidelity: literal
study:
  run: ${experiment}_literal_s${seed}
