from .base import Scenario
from .debris import Debris
from .muling import Muling

SCENARIOS: dict[str, type[Scenario]] = {"debris": Debris, "muling": Muling}

__all__ = ["SCENARIOS", "Scenario", "Debris", "Muling"]
