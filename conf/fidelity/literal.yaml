# @package _global_
# The paper read literally where this project departs from it (docs/fidelity.md): the paper's reward
# (no retreat penalty), Table II's ρ = 1.0 and ζ = 1e-5, and Table I's network (network=table1) at
# its 64 channels, for the robot and the sensors. The learner's shape (collector batch, replay
# ratio, ε schedule) stays the budget's: the paper does not give it. The sensors' reward window
# stays K_p slots (the paper's overlapping K_p + 1 is not implemented; it changes no benchmark,
# whose buoys do not learn). Composes over any budget: +fidelity=literal.
env:
  retreat_penalty: false
  rho: 1.0
robot:
  network: table1
  width: 64
  lr: 1.0e-5
sensors:
  network: table1
  width: 64
  lr: 1.0e-5
