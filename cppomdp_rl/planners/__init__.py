from .belief import BeliefPlanner
from .oracle import OraclePlanner, RandomRobot, distance_fields

# Robots that plan on the env they act in, by the names configs and CLIs use: build with PLANNERS[name](env).
PLANNERS = {"oracle": OraclePlanner, "belief": BeliefPlanner}
# The robots an evaluation or a rendering may name instead of a learned one.
ROBOTS = ("random", *PLANNERS)

__all__ = ["PLANNERS", "ROBOTS", "BeliefPlanner", "OraclePlanner", "RandomRobot", "distance_fields"]
