"""cppomdp_rl: learning what to communicate and how to act, on TorchRL."""

from .envs import CPPOMDPEnv, EnvConfig

__all__ = ["CPPOMDPEnv", "EnvConfig"]
__version__ = "0.1.0"
