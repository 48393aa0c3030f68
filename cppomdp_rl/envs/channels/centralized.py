"""CJCC and the NC benchmarks: one sensor sees the whole map and sends one block, always delivered."""

from __future__ import annotations

import torch

from .base import Channel, Delivery


class Centralized(Channel):
    name = "centralized"
    action_is_block = True

    @classmethod
    def sensors(cls, cfg):
        return 1

    @classmethod
    def actions(cls, cfg):
        return cfg.C

    @classmethod
    def sensor_label(cls, g):
        return "the sensor"

    def transmitting(self, actions):
        return torch.ones_like(actions, dtype=torch.bool)  # the one sensor sends a block every communication slot

    def deliver(self, actions, comm):
        block = actions[:, 0]
        collided, _ = self._none(comm)
        return Delivery(self.block_cells(block, comm), comm.long(), collided, torch.where(comm, block, -1))

    def views(self, true_map):
        return true_map[:, None]
