"""Debris avoidance (paper Appendix A): three two-row walls, each with one drifting opening."""

from __future__ import annotations

import torch

from ..grid import FREE, OBSTACLE
from .base import Scenario, closer


class Debris(Scenario):
    name = "debris"
    STATE = ("openings", "walls")

    @classmethod
    def check(cls, cfg):
        return None if cfg.N >= 8 else ("N", "an integer >= 8 for the debris task (three disjoint two-row walls)")

    def __init__(self, cfg, grid, batch):
        super().__init__(cfg, grid, batch)
        N = cfg.N
        # 1-indexed rows {2,3}, {N/2, N/2+1}, {N-2, N-1} of SPEC.md, here 0-indexed.
        rows = torch.tensor([[1, 2], [N // 2 - 1, N // 2], [N - 3, N - 2]], device=self.device)
        wall_of_row = torch.full((N + 1,), -1, dtype=torch.long, device=self.device)  # row N: off-map
        wall_of_row[rows.flatten()] = torch.arange(3, device=self.device).repeat_interleave(2)
        self.wall_of_row = wall_of_row
        self.in_wall = wall_of_row[:N] >= 0  # [N]
        self.openings = torch.zeros(batch, 3, dtype=torch.long, device=self.device)  # z_j, column index
        self.walls = torch.full((batch, cfg.N**2), FREE, dtype=torch.uint8, device=self.device)

    def _set(self, rows, openings):
        N = self.cfg.N
        self.openings[rows] = openings
        z_of_row = openings[:, self.wall_of_row[:N].clamp(min=0)]  # [n, N]
        wall = self.in_wall[None, :, None] & (self.grid.xs[None] != z_of_row[:, :, None])
        self.walls[rows] = (FREE + (OBSTACLE - FREE) * wall.to(torch.uint8)).flatten(1)

    def reset(self, rows, robot, generator):
        self._set(rows, torch.randint(self.cfg.N, (rows.numel(), 3), generator=generator, device=self.device))

    def drift(self, mask, generator):
        rows = mask.nonzero().squeeze(-1)
        if rows.numel():
            self._set(rows, self.drifter(self.openings[rows], generator))

    def true_map(self, robot_cell):
        """`robot_cell` [B] or [B, robots]: with robot_cell_stays_free no wall closes over a robot."""
        if self.cfg.robot_cell_stays_free:
            return self.walls.scatter(1, robot_cell.reshape(self.B, -1), FREE)
        return self.walls.clone()

    def progress(self, pos, attempted, action, vessel, entering):
        """χ per robot: `pos` [B, 2] (one robot) or [B, robots, 2], the rest alike."""
        N = self.cfg.N
        x, y = pos[..., 0], pos[..., 1]
        up_free = (action == 2) & (entering == FREE)  # (1) moves up into a free cell
        j = self.wall_of_row[(y + 1).clamp(max=N)]  # wall right above the robot, -1 if none
        z = self.openings.gather(1, j.clamp(min=0).reshape(self.B, -1)).view_as(j)
        toward_gap = (j >= 0) & ((attempted[..., 0] - z).abs() < (x - z).abs())  # (2)
        v = vessel.view(self.B, *([1] * (pos.dim() - 2)), 2)
        top_row = (y == N - 1) & closer(attempted, pos, v)  # (3)
        return up_free | toward_gap | top_row

    def stage(self, pos):
        return pos[..., 1].float() / (self.cfg.N - 1)
