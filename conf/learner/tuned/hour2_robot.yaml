# budget=hour2's robot learner, measured on CC and CJCC muling at Table II's collector shape
# (docs/findings.md, "Can the one-hour reproduction learn partial-information muling?"):
# - the dueling head, the one learner option ahead of plain DQN on every seed of
#   +study=learner_options and +study=counted_muling;
# - replay ratio 2 (64 gradient steps of 128 samples per 4 096-slot batch) on twice the episodes of
#   ratio 4 in the same time: on this CPU the gradient steps are the cost and fresh episodes are
#   almost free, and at equal steps the fresher replay learns more (CC muling 72 % against 30 %);
# - width 32, ε annealed over the first 20 % of a phase, as budget=hour.
width: 32
updates_per_batch: 64
eps_fraction: 0.2
dueling: true
