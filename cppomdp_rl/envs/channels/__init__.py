from .base import Channel, Delivery
from .centralized import Centralized
from .distributed import Distributed
from .oracle import Oracle

CHANNELS: dict[str, type[Channel]] = {"centralized": Centralized, "distributed": Distributed, "oracle": Oracle}

__all__ = ["CHANNELS", "Channel", "Delivery", "Centralized", "Distributed", "Oracle"]
