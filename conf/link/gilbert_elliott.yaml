# @package env.link
# Bursty loss: a good and a bad state, one step of the chain per communication slot. These values
# lose everything in the bad state and nothing in the good one: stationary P(bad) = 0.1 / (0.1 + 0.4)
# = 0.2, the mean loss of link=erasure's p = 0.2, in bursts of 1 / p_bg = 2.5 communication slots.
model: gilbert_elliott
p_gb: 0.1
p_bg: 0.4
loss_good: 0.0
loss_bad: 1.0
