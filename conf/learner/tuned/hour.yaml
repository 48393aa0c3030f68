# budget=hour's learner, for robot.* and sensors.*, measured on Table II's collector shape
# (256 grids x 16 slots) at 2 500 robot episodes (docs/findings.md, "Can the one-hour reproduction
# use Table II's training path?"): replay ratio 4, i.e. 128 gradient steps x 128 samples per 4 096-slot
# batch (OC muling median 31, 98.8 % against 43, 91.0 % on the laptop shape in the same time;
# ratio 1: 69, ratio 2: 53), every strategy alike; width 32; ε annealed over the first 20 % of a phase.
width: 32
updates_per_batch: 128
eps_fraction: 0.2
