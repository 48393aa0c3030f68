"""The learners, by the names configs use: each a config class that names its learner class
(learners/base.py). The trainer builds a group's learner with `make_learner` and a finished run's
greedy policy with `greedy_policy`, whatever the learner."""

from __future__ import annotations

import torch

from ..envs.config import EnvConfig
from .base import Learner, LearnerConfig
from .dqn import DQNConfig
from .pqn import PQNConfig

LEARNERS: dict[str, type[LearnerConfig]] = {c.algorithm: c for c in (DQNConfig, PQNConfig)}


def config_class_of(keys) -> type[LearnerConfig]:
    """The registered learner config that a recorded section's `keys` belong to (a run's config.yaml
    says its learner by its keys: PQN's extend DQN's): the smallest whose fields hold them all."""
    from dataclasses import fields

    fitting = [c for c in LEARNERS.values() if set(keys) <= {f.name for f in fields(c)}]
    if not fitting:
        raise ValueError(f"no learner has the keys {sorted(keys)}")
    return min(fitting, key=lambda c: len(fields(c)))


def make_learner(group: str, cfg: LearnerConfig, env_cfg: EnvConfig, device: torch.device | str = "cpu",
                 precision: str = "fp32", compile: bool = False, demo_capacity: int = 0) -> Learner:
    """The group's learner for `cfg` (for DQN's sensor group with sensors.learner=vdn|qmix, mixing)."""
    return cfg.associated_class()(group, cfg, env_cfg, device, precision, compile, demo_capacity)


def greedy_policy(group: str, cfg: LearnerConfig, env_cfg: EnvConfig, device: torch.device | str = "cpu",
                  precision: str = "fp32"):
    """The group's greedy policy for `cfg` and nothing else (no optimizer, buffer or target network):
    what a finished run's checkpoints/policy.pt loads into."""
    return cfg.associated_class().greedy_policy(group, cfg, env_cfg, device, precision)


__all__ = ["LEARNERS", "Learner", "LearnerConfig", "config_class_of", "make_learner", "greedy_policy"]
