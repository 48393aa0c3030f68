"""DJCC: G buoys, buoy g sees and may send only block g, over a collision channel.

A block is delivered iff exactly one buoy transmits; with two or more, every transmitter collides.
"""

from __future__ import annotations

import torch

from .base import Channel, Delivery


class Distributed(Channel):
    name = "distributed"
    collides = True

    @classmethod
    def sensors(cls, cfg):
        return cfg.G

    @classmethod
    def actions(cls, cfg):
        return 2  # silent or transmit

    @classmethod
    def check(cls, cfg):
        return None if cfg.G == cfg.C else ("G", f"equal to the number of blocks C={cfg.C} (one buoy per block)")

    @classmethod
    def sensor_label(cls, g):
        return f"buoy {g}"

    def transmitting(self, actions):
        return actions == 1

    def deliver(self, actions, comm):
        talking = (actions == 1) & comm[:, None]  # [B, G]
        n_tx = talking.sum(-1)
        single = n_tx == 1
        block = talking.to(torch.uint8).argmax(-1)  # the lone transmitter where single
        collided = talking & (n_tx >= 2)[:, None]
        return Delivery(self.block_cells(block, single), n_tx, collided, torch.where(single, block, -1))

    def views(self, true_map):
        own = self.grid.blocks.flatten(1).to(torch.uint8)  # [G, N*N]; UNKNOWN is 0 outside
        return true_map[:, None] * own[None]
