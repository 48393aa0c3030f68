# Entry point of `python -m cppomdp_rl`. Pick an experiment (+experiment=djcc_muling) or the
# groups one by one (scenario=debris strategy=cc budget=smoke); override any key (env.K_p=3).
defaults:
  - train_schema          # the typed schema (cppomdp_rl/config/schema.py)
  - learner@robot: dqn    # conf/learner/dqn.yaml mirrors cppomdp_rl/learners/dqn.py
  - learner@sensors: dqn
  - scenario: muling
  - link: ideal           # env.link: ideal (the paper), erasure or gilbert_elliott; env.link.delay
  - reward: retreat_penalty  # env's reward options: retreat_penalty (a departure, docs/fidelity.md) or paper
  - strategy: cjcc        # after the learners: a strategy may tune them (djcc does)
  - budget: fast          # last: a budget picks the learner presets it needs (conf/learner/tuned/)
  - override hydra/job_logging: stdout
  - _self_

# Defaults are written once, in the schema (cppomdp_rl/config/schema.py: seed 0, device cpu, env_backend
# auto, ...); this file only composes the groups and ties the run's name and channel to them.
experiment: ${strategy.name}_${env.task}${robots_suffix:${env.n_robots},${env.robots_send},${env.delivery}}  # _2robots: a team of two
strategy:  # a strategy is written once, in cppomdp_rl/config/strategies.py; conf/strategy/ names it
  channel: ${strategy_fact:${strategy.name},channel}
  learn_sensors: ${strategy_fact:${strategy.name},learn_sensors}
  sender: ${strategy_fact:${strategy.name},sender}
env:
  channel: ${strategy.channel}

hydra:
  output_subdir: null     # the run writes its own validated config.yaml
  # ${run_id:} (cppomdp_rl/config/schema.py): a random suffix, so that runs started in the same second get
  # folders of their own; a run refuses a folder that holds files (only resume= writes there).
  run:
    dir: outputs/${experiment}/${now:%Y-%m-%d_%H-%M-%S}_${run_id:}
  sweep:
    dir: multirun/${experiment}/${now:%Y-%m-%d_%H-%M-%S}_${run_id:}
    subdir: ${hydra.job.num}
  job:
    chdir: false
