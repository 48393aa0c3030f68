from .belief import BeliefPlanner
from .oracle import OraclePlanner, RandomRobot, distance_fields

__all__ = ["BeliefPlanner", "OraclePlanner", "RandomRobot", "distance_fields"]
