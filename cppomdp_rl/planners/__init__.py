from .belief import BeliefPlanner
from .oracle import OraclePlanner, RandomRobot, distance_fields

# Robots that plan on the env they act in, by the names configs and CLIs use: build with PLANNERS[name](env).
PLANNERS = {"oracle": OraclePlanner, "belief": BeliefPlanner}

__all__ = ["PLANNERS", "BeliefPlanner", "OraclePlanner", "RandomRobot", "distance_fields"]
