"""CJCC and the NC benchmarks: one sensor sees the whole map and sends one block, always delivered."""

from __future__ import annotations

import torch

from .base import Channel, Delivery


class Centralized(Channel):
    name = "centralized"

    def deliver(self, actions, comm):
        block = actions[:, 0]
        collided, _ = self._none(comm)
        return Delivery(self.block_cells(block, comm), comm.long(), collided, torch.where(comm, block, -1))

    def views(self, true_map):
        return true_map[:, None]
