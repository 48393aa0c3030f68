from .config import EnvConfig
from .cppomdp_env import CPPOMDPEnv

__all__ = ["CPPOMDPEnv", "EnvConfig"]
