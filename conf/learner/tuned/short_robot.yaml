# The robot's learner for the short budgets (fast, laptop), measured on OC muling at 1 500 episodes
# (docs/findings.md): conv width 32 (2.7x cheaper per step than Table I's 64) with 8 gradient steps
# per 256-slot collector batch.
width: 32
updates_per_batch: 8
