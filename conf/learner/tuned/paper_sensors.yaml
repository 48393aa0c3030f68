# The sensors' learner at Table II's budget: width 32, ε annealed over the first 20 % of each phase,
# 8 gradient steps per 4 096-decision batch (a decision is K_p slots of the frozen robot).
width: 32
eps_fraction: 0.2
updates_per_batch: 8
