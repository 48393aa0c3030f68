# @package _global_
# The paper's one-step DQN, as budget=paper has it.
study:
  run: ${experiment}_baseline_s${seed}
