"""Gymnasium spaces from the env's TorchRL specs, and the step a sender and the env take together."""

from __future__ import annotations

import numpy as np
import torch
from gymnasium import spaces

from ..envs import CPPOMDPEnv


def box(spec, per: tuple = ()) -> spaces.Box:
    """A uint8 Box of one grid's (and one agent's) slice of a Bounded TorchRL spec."""
    shape = tuple(spec.shape[1 + len(per):]) if per else tuple(spec.shape[1:])
    low, high = int(spec.space.low.min()), int(spec.space.high.max())
    return spaces.Box(low, high, shape=shape, dtype=np.uint8)


def robot_space(env: CPPOMDPEnv) -> tuple[spaces.Box, spaces.Discrete]:
    obs = env.full_observation_spec["robot", "observation"]
    return box(obs), spaces.Discrete(env.full_action_spec["robot", "action"].space.n)


def sensor_space(env: CPPOMDPEnv) -> tuple[spaces.Box, spaces.Discrete]:
    obs = env.full_observation_spec["sensors", "observation"]
    return box(obs, per=(env.G,)), spaces.Discrete(env.full_action_spec["sensors", "action"].space.n)


def step(env: CPPOMDPEnv, td, robot_action: torch.Tensor, sensor_action: torch.Tensor):
    """One slot of every grid: (the step's "next" tensordict, the tensordict to act on next, with
    the grids that ended reset)."""
    td.set(("robot", "action"), robot_action.to(env.device))
    td.set(("sensors", "action"), sensor_action.to(env.device))
    out, following = env.step_and_maybe_reset(td)
    return out.get("next"), following


__all__ = ["box", "robot_space", "sensor_space", "step"]
