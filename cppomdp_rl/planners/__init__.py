from .oracle import OraclePlanner, RandomRobot, distance_fields

__all__ = ["OraclePlanner", "RandomRobot", "distance_fields"]
