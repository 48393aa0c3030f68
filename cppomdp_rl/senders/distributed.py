"""Senders for the collision channel, where each buoy decides on its own."""

from __future__ import annotations

import torch

from ..envs.channels import CHANNELS
from .base import Sender


class Aloha(Sender):
    """Slotted ALOHA: every buoy transmits with probability p (default 1/G), independently."""

    def __init__(self, cfg, seed: int = 0, p: float | None = None):
        super().__init__(cfg, seed)
        if not CHANNELS[cfg.channel].collides:  # each buoy decides alone whether to transmit
            raise ValueError(f"aloha needs env.channel='distributed', got {cfg.channel!r}")
        self.p = 1.0 / cfg.G if p is None else float(p)
        if not 0.0 <= self.p <= 1.0:
            raise ValueError(f"aloha p={p!r} is invalid: must be in [0, 1]")

    def act(self, obs, slot):
        u = torch.rand(obs.shape[:2], generator=self.rng(obs.device), device=obs.device)
        return (u < self.p).long()


class Silent(Sender):
    """No sender action matters (the oracle channel delivers everything anyway)."""

    def act(self, obs, slot):
        return torch.zeros(obs.shape[:2], dtype=torch.long, device=obs.device)
