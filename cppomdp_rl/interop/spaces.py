"""Gymnasium spaces from the env's TorchRL specs, the sensor side of the robot-only faces (a named
sender or a finished run's), and the step a sender and the env take together."""

from __future__ import annotations

import numpy as np
import torch
from gymnasium import spaces

from ..envs import CPPOMDPEnv, EnvConfig
from ..senders import make_sender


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


def sender_factory(sender, cfg: EnvConfig):
    """`seed -> sender module` from a sender's name (checked against `cfg` now, not at reset) or a
    factory as given (`run_sender`)."""
    if callable(sender):
        return sender
    make_sender(sender, cfg)  # an unknown or unfitting sender is refused here
    return lambda seed: make_sender(sender, cfg, seed=seed)


def run_sender(run_dir, device: str = "cpu"):
    """(the run's EnvConfig, `seed -> sender`) of a finished run: its learned sensors' greedy policy
    (JCC), or its benchmark's sender; the robot-only faces play it as their sensor side."""
    from ..training.load import load_run
    from ..training.run import load_run_config

    n_robots = load_run_config(run_dir, key="run_dir").env.n_robots  # before any weights are read
    if n_robots != 1:
        raise ValueError(f"{run_dir}: env.n_robots={n_robots}; the robot-only faces have one robot")
    cfg, _, senders = load_run(run_dir, device)
    return cfg.env, senders


def step(env: CPPOMDPEnv, td, robot_action: torch.Tensor, sensor_action: torch.Tensor):
    """One slot of every grid: (the step's "next" tensordict, the tensordict to act on next, with
    the grids that ended reset)."""
    td.set(("robot", "action"), robot_action.to(env.device))
    td.set(("sensors", "action"), sensor_action.to(env.device))
    out, following = env.step_and_maybe_reset(td)
    return out.get("next"), following


__all__ = ["box", "robot_space", "run_sender", "sender_factory", "sensor_space", "step"]
