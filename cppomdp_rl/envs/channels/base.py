"""A channel decides, from the sensors' actions at a communication slot, which cells reach the robot.

A channel also defines what each sensor sees (its view of the true map), how many sensors there
are and how many actions each has. New channels subclass `Channel` and register in `CHANNELS`.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING

import torch

if TYPE_CHECKING:  # envs/config.py imports channels/link.py: no import cycle at run time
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
