"""Robots that also send (env.robots_send): the CP-POMDP's coordination case, where a node is both a
robot and a sensor. Each robot out on the mission may broadcast its own field of view on the
collision channel the buoys use (DJCC's, or NC's silent one: the team alone).

- "aloha": each robot transmits with probability env.robot_send_p at every communication slot
  (slotted ALOHA; the draws come from a generator of their own, so the maps and starts stay those
  of the same seed without robot senders);
- "learned": the robot's action also says whether to send (action = move + 4·send, 8 actions).

The collision rule is the channel's: a message (a buoy's block or a robot's view) is delivered iff it
is the slot's only transmission; with two or more, every transmitter collides. A robot's view is the
cells it senses at the new slot (the true map there, as a buoy's block is), and it reaches the whole
team as a buoy's block does.
"""

from __future__ import annotations

import torch

from ..grid import FREE, UNKNOWN
from .base import Channel, Delivery

ROBOT_SENDING = ("never", "aloha", "learned")
SEND_SEED = 0x53454E44  # the ALOHA draws' generator: the env's seed XOR this


class RobotSenders:
    # Per robot and episode ([B, L] counts, episode keys): communication slots it was out on, those
    # when its view held news for a teammate (RobotSenders.news), its
    # transmissions, those with news, and its messages delivered (alone on the channel).
    COUNTERS = ("robot_comm_slots", "robot_news_slots", "robot_transmissions", "robot_news_transmissions",
                "robot_deliveries")

    def __init__(self, mode: str, p: float, channel: Channel, grid, device: torch.device):
        if mode not in ROBOT_SENDING[1:]:
            raise ValueError(f"env.robots_send={mode!r}: RobotSenders takes one of {ROBOT_SENDING[1:]}")
        self.mode, self.p, self.channel, self.grid = mode, p, channel, grid
        self.rng = torch.Generator(device=device)

    def seed(self, seed: int | None) -> None:
        self.rng.manual_seed((0 if seed is None else int(seed)) ^ SEND_SEED)

    def split(self, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """A robot action [B, L] as (move in [0, 4), the learned send bit or None)."""
        return (action % 4, action >= 4) if self.mode == "learned" else (action, None)

    def sending(self, send_bit: torch.Tensor | None, can_send: torch.Tensor) -> torch.Tensor:
        """[B, L] bool: the robots that transmit, of those that `can_send` (out, at a live
        communication slot). ALOHA draws for every robot every call, so the stream does not depend
        on which robots are out."""
        if self.mode == "learned":
            return send_bit & can_send
        draw = torch.rand(can_send.shape, generator=self.rng, device=can_send.device)
        return (draw < self.p) & can_send

    def views(self, pos: torch.Tensor) -> torch.Tensor:
        """[B, L, F] the cell ids each robot at `pos` [B, L, 2] senses, and would send."""
        return self.grid.fov_cells[self.grid.cell_id(pos)]

    def news(self, belief: torch.Tensor, true_map: torch.Tensor, views: torch.Tensor, others: torch.Tensor) -> torch.Tensor:
        """[B, L] bool: the robots whose `views` [B, L, F] correct some teammate's `belief`
        [B, L, N*N] (from the slot before) on `true_map` [B, N*N]: a cell it believes wrong, other
        than an empty cell it has never seen (a target or a wall it does not know, or one that has
        moved). `others` [L, L] marks the pairs of distinct robots. What makes a message worth sending."""
        B, L = views.shape[:2]
        views = views.flatten(1)  # [B, L*F]: robot l's view cells
        held = belief.gather(2, views[:, None].expand(B, L, -1))  # [B, m, L*F]: robot m's belief there
        truth = true_map.gather(1, views)[:, None]
        wrong = (held != truth) & ~((held == UNKNOWN) & (truth == FREE))
        return (wrong.view(B, L, L, -1).any(-1) & others).any(1)  # [B, m, l] → any teammate m

    def merge(self, d: Delivery, sensor_action: torch.Tensor, comm: torch.Tensor, robots: torch.Tensor,
              views: torch.Tensor) -> tuple[Delivery, torch.Tensor, torch.Tensor]:
        """The slot's delivery with the robots' transmissions `robots` [B, L] on the same collision
        channel, of their `views` [B, L, F] at the new slot. Returns (delivery, robots that
        collided [B, L], the robot whose view was delivered [B, L] one-hot or all False)."""
        buoys = self.channel.transmitting(sensor_action) & comm[:, None]  # [B, G]
        n_buoys, n_robots = buoys.sum(-1), robots.sum(-1)
        n_all = n_buoys + n_robots
        alone = n_all == 1
        buoy_alone, robot_alone = alone & (n_buoys == 1), alone & (n_robots == 1)
        sender = robots.to(torch.uint8).argmax(-1)  # the lone robot where robot_alone
        view = views.gather(1, sender[:, None, None].expand(-1, 1, views.shape[-1]))[:, 0]  # [B, F]
        cells = torch.cat([torch.where(buoy_alone[:, None], d.cells, -1),
                           torch.where(robot_alone[:, None], view, -1)], -1)
        collided = d.collided | (buoys & (n_all >= 2)[:, None])
        merged = Delivery(cells, n_all, collided, torch.where(buoy_alone, d.block, -1))
        return merged, robots & (n_all >= 2)[:, None], robots & robot_alone[:, None]


__all__ = ["ROBOT_SENDING", "RobotSenders"]
