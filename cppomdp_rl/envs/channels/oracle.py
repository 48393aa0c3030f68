"""OC: no bottleneck; the whole true map reaches the robot every slot (M̂ = M, Δ = 0)."""

from __future__ import annotations

import torch

from .base import Channel, Delivery


class Oracle(Channel):
    name = "oracle"
    whole_map = True

    @classmethod
    def sensors(cls, cfg):
        return 1

    @classmethod
    def actions(cls, cfg):
        return 1  # nothing to choose

    def deliver(self, actions, comm):
        collided, block = self._none(comm)
        return Delivery(None, torch.zeros_like(block), collided, block)

    def views(self, true_map):
        return true_map[:, None]
