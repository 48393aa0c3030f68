"""A channel decides, from the sensors' actions at a communication slot, which cells reach the robot.

A channel also owns its facts: how many sensors there are and how many actions each has, what
each sensor sees (its view of the true map), whether transmissions collide, whether a link can lie
under it, what a sensor is called. Everything outside the simulator asks the channel class
(`CHANNELS[name]`), never its name. A new channel is one file here, registered in `CHANNELS`, and
one conf/strategy file that names it.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING

import torch

if TYPE_CHECKING:  # envs/config.py validates against the registry of channels: no import at run time
    from ..config import EnvConfig
    from ..grid import Grid


@dataclass
class Delivery:
    cells: torch.Tensor | None  # [B, m] long: delivered cell ids, -1 for none; None = the whole map
    transmissions: torch.Tensor  # [B] long: sensors that transmitted this slot
    collided: torch.Tensor  # [B, G] bool: sensors that transmitted into a collision
    block: torch.Tensor  # [B] long: the delivered block, -1 if none (or the whole map)


class Channel(abc.ABC):
    name: str = ""
    collides: bool = False  # two transmissions at once deliver nothing (each buoy decides alone)
    whole_map: bool = False  # the whole true map every slot: no bandwidth to schedule and no link under it
    action_is_block: bool = False  # one sensor whose action is the block it sends (the senders' format)

    @classmethod
    @abc.abstractmethod
    def sensors(cls, cfg: EnvConfig) -> int:
        """G: how many sensors act on this channel."""

    @classmethod
    @abc.abstractmethod
    def actions(cls, cfg: EnvConfig) -> int:
        """How many actions each sensor has."""

    @classmethod
    def check(cls, cfg: EnvConfig) -> tuple[str, str] | None:
        """What is wrong with `cfg` for this channel, as (env key, what it must be); None: nothing."""
        return None

    @classmethod
    def sensor_label(cls, g: int) -> str:
        """What sensor g is called (the rendered episodes' captions)."""
        return f"sensor {g}"

    def transmitting(self, actions: torch.Tensor) -> torch.Tensor:
        """[B, G] bool: the sensors whose `actions` [B, G] transmit at a communication slot."""
        return torch.zeros_like(actions, dtype=torch.bool)

    def __init__(self, cfg: EnvConfig, grid: Grid, batch: int):
        self.cfg, self.grid, self.B = cfg, grid, batch
        self.G, self.n_actions = cfg.n_sensors, cfg.sensor_actions

    @abc.abstractmethod
    def deliver(self, actions: torch.Tensor, comm: torch.Tensor) -> Delivery:
        """`actions` [B, G] long, `comm` [B] bool (a live communication slot)."""

    @abc.abstractmethod
    def views(self, true_map: torch.Tensor) -> torch.Tensor:
        """Each sensor's own view M̂_g [B, G, N*N] (UNKNOWN outside what it senses); `true_map` is [B, N*N]."""

    def block_cells(self, block: torch.Tensor, delivered: torch.Tensor) -> torch.Tensor:
        return torch.where(delivered[:, None], self.grid.block_cells[block], -1)

    def _none(self, comm: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return (torch.zeros(self.B, self.G, dtype=torch.bool, device=comm.device),
                torch.full((self.B,), -1, dtype=torch.long, device=comm.device))
