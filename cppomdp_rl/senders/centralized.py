"""Block-choosing senders: RC (random), CC (closest), round-robin and max-age-first."""

from __future__ import annotations

import torch

from .base import BlockChooser, robot_xy


class RandomBlock(BlockChooser):
    """RC: a uniformly random block at every communication slot."""

    def choose(self, robot_obs, slot):
        return torch.randint(self.cfg.C, (robot_obs.shape[0],), generator=self.rng(robot_obs.device), device=robot_obs.device)


class ClosestBlock(BlockChooser):
    """CC: the block whose centre is closest to the robot (ties: lowest block index); with several
    robots, to each robot in turn, one per communication period."""

    def choose(self, robot_obs, slot):
        turn = (slot // self.cfg.K_p) % self.cfg.n_robots + 1
        xy = robot_xy(robot_obs, turn).float()
        d = ((xy[:, None, :] - self.grid(robot_obs.device).block_centres[None]) ** 2).sum(-1)
        return d.argmin(-1)  # argmin returns the first minimum: the lowest index wins ties


class RoundRobin(BlockChooser):
    """Blocks 0, 1, ..., C-1 in turn, one per communication period."""

    def choose(self, robot_obs, slot):
        return (slot // self.cfg.K_p) % self.cfg.C


class MaxAgeFirst(BlockChooser):
    """The block whose cells the robot knows least recently (largest mean AoI; ties: lowest index)."""

    def choose(self, robot_obs, slot):
        blocks = self.grid(robot_obs.device).blocks.float()  # [C, N, N]
        age = torch.einsum("bxy,cxy->bc", robot_obs[:, 1].float(), blocks)
        return age.argmax(-1)
