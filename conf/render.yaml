# `python -m cppomdp_rl.cli.render`: see cppomdp_rl/viz/render.py. Writes one GIF or MP4 per episode.
defaults:
  - render_schema
  - override hydra/job_logging: stdout
  - _self_
hydra:
  output_subdir: null
  run:
    dir: .
