# The robot's learner at Table II's budget (budget=paper), chosen by measurement on OC muling
# (docs/fidelity.md, docs/findings.md):
# - replay ratio 1: 32 gradient steps × 128 samples per 4 096-slot batch (256 grids × 16 slots);
#   at Table II's own 4 steps per batch the robot makes ~10 000 gradient steps in 100 000 episodes
#   and learns nothing;
# - lr 1e-3 (the schema's), not Table II's ζ = 1e-5: 1e-5 with ~10^4-10^5 steps does not move;
# - ε from 0.9 to 0.1 over the first 20 % of each phase (20 000 robot episodes, as in the measured
#   OC / CC muling probes), then 0.1: annealed over all 100 000, the robot spends half the phase
#   near-random and its 100-slot failures make the phase ~3x longer;
# - width 32, as at the short budgets.
width: 32
updates_per_batch: 32
eps_fraction: 0.2
