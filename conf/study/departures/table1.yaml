# @package _global_
# Table I read literally (network=table1: it sees 49 of the 144 cells, docs/fidelity.md, "The network")
# instead of the tiled network.
study:
  run: ${experiment}_table1_s${seed}
robot:
  network: table1
sensors:
  network: table1
