"""Debris avoidance (paper Appendix A): three two-row walls, each with one drifting opening."""

from __future__ import annotations

import torch

from ..grid import FREE, OBSTACLE
from .base import Scenario, closer


class Debris(Scenario):
    name = "debris"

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

    def reset(self, rows, robot, generator):
        self.openings[rows] = torch.randint(
            self.cfg.N, (rows.numel(), 3), generator=generator, device=self.device
        )

    def drift(self, mask, generator):
        self.openings = torch.where(mask[:, None], self.drifter(self.openings, generator), self.openings)

    def true_map(self, robot_cell):
        B, N = self.B, self.cfg.N
        z_of_row = self.openings[:, self.wall_of_row[:N].clamp(min=0)]  # [B, N]
        wall = self.in_wall[None, :, None] & (self.grid.xs[None] != z_of_row[:, :, None])
        m = (FREE + (OBSTACLE - FREE) * wall.to(torch.uint8)).view(B, N * N)
        if self.cfg.robot_cell_stays_free:
            m = m.scatter(1, robot_cell[:, None], FREE)
        return m.view(B, N, N)

    def progress(self, pos, attempted, action, vessel, entering):
        N = self.cfg.N
        x, y = pos[:, 0], pos[:, 1]
        up_free = (action == 2) & (entering == FREE)  # (1) moves up into a free cell
        j = self.wall_of_row[(y + 1).clamp(max=N)]  # wall right above the robot, -1 if none
        z = self.openings.gather(1, j.clamp(min=0)[:, None]).squeeze(1)
        toward_gap = (j >= 0) & ((attempted[:, 0] - z).abs() < (x - z).abs())  # (2)
        top_row = (y == N - 1) & closer(attempted, pos, vessel)  # (3)
        return up_free | toward_gap | top_row

    def stage(self, pos):
        return pos[:, 1].float() / (self.cfg.N - 1)

    def state_dict(self):
        return {"openings": self.openings}
