"""Data muling (paper Appendix B): visit every drifting target node, then reach the vessel."""

from __future__ import annotations

import torch

from ..grid import FREE, TARGET
from .base import Scenario, closer, distance, same_cell


class Muling(Scenario):
    name = "muling"
    STATE = ("targets", "active")

    def __init__(self, cfg, grid, batch):
        super().__init__(cfg, grid, batch)
        T = cfg.n_targets
        self.targets = torch.zeros(batch, T, 2, dtype=torch.long, device=self.device)  # (x, y)
        self.active = torch.zeros(batch, T, dtype=torch.bool, device=self.device)

    def reset(self, rows, robot, generator):
        n, T = rows.numel(), self.cfg.n_targets
        self.targets[rows] = torch.randint(self.cfg.N, (n, T, 2), generator=generator, device=self.device)
        self.active[rows] = True

    def drift(self, mask, generator):
        rows = mask.nonzero().squeeze(-1)
        if rows.numel():
            t = self.targets[rows]
            moved = self.drifter(t, generator)  # each coordinate independently
            self.targets[rows] = torch.where(self.active[rows][..., None], moved, t)

    def visit(self, pos, mask):
        here = same_cell(self.targets, pos[:, None])
        self.active = self.active & ~(here & mask[:, None])

    def remaining(self):
        return self.active.sum(-1)

    def true_map(self, robot_cell):
        B, N = self.B, self.cfg.N
        cells = self.grid.cell_id(self.targets)  # [B, T]
        values = torch.where(self.active, TARGET, FREE).to(torch.uint8)
        m = torch.full((B, N * N), FREE, dtype=torch.uint8, device=self.device)
        # amax, not a plain scatter: two targets may share a cell, one visited, one not.
        return m.scatter_reduce(1, cells, values, reduce="amax")

    def progress(self, pos, attempted, action, vessel, entering):
        t, act = self.targets, self.active
        n_active = act.sum(-1)
        nearer = closer(attempted[:, None], pos[:, None], t)  # [B, T]
        if self.cfg.n_targets == 2:
            d_robot = distance(pos[:, None], t)  # [B, 2]
            d_vessel = distance(t, vessel[:, None])  # [B, 2]
            # Visiting i first is shorter: ‖x−t_i‖ + ‖t_j−x_v‖ < ‖x−t_j‖ + ‖t_i−x_v‖ (t_i–t_j cancels).
            first = d_robot + d_vessel.flip(-1) < d_robot.flip(-1) + d_vessel
            two_left = (n_active == 2) & (nearer & first).any(-1)
        else:
            two_left = torch.zeros_like(n_active, dtype=torch.bool)
        one_left = (n_active == 1) & (nearer & act).any(-1)
        none_left = (n_active == 0) & closer(attempted, pos, vessel)
        return two_left | one_left | none_left

    def waypoints(self):
        return self.targets

    def plan_field(self, fields, here, waypoints):
        """The first target of the shorter visiting order while any is left, then the vessel."""
        B, active = self.B, self.active
        at = lambda f, cell: f.gather(1, cell[:, None]).squeeze(1)  # noqa: E731
        first = torch.zeros(B, dtype=torch.long, device=self.device)
        if active.shape[1] == 2:
            # tour cost via t0 then t1, and via t1 then t0
            c01 = at(fields[1], here) + at(fields[2], waypoints[:, 0]) + at(fields[0], waypoints[:, 1])
            c10 = at(fields[2], here) + at(fields[1], waypoints[:, 1]) + at(fields[0], waypoints[:, 0])
            first = torch.where(active.all(-1), (c10 < c01).long(), active[:, 1].long())
        cells = fields.shape[-1]
        target_field = torch.stack(list(fields[1:]), 1).gather(1, first[:, None, None].expand(B, 1, cells)).squeeze(1)
        return torch.where(active.any(-1)[:, None], target_field, fields[0])

    def stage(self, pos):
        return (~self.active).sum(-1).float() / self.cfg.n_targets
