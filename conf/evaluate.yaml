# `python -m cppomdp_rl.cli.evaluate`: see cppomdp_rl/cli/evaluate.py. Writes nothing unless out=<file>.
defaults:
  - evaluate_schema
  - override hydra/job_logging: stdout
  - _self_
hydra:
  output_subdir: null
  run:
    dir: .
