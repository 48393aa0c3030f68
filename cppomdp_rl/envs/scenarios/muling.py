"""Data muling (paper Appendix B): visit every drifting target node, then reach the vessel."""

from __future__ import annotations

import torch

from ..grid import FREE, TARGET
from .base import Scenario, closer, distance, same_cell, sq_distance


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
        if pos.dim() == 2:  # one robot: [B, 2], [B] (the hot path: no robot axis to resolve)
            here = same_cell(self.targets, pos[:, None]) & mask[:, None]  # [B, T]
            visited = (self.active & here).sum(1)
            self.active = self.active & ~here
            return visited
        here = same_cell(self.targets[:, :, None], pos[:, None]) & mask[:, None]  # [B, T, robots]
        now = self.active[..., None] & here
        self.active = self.active & ~here.any(-1)
        return (now & (now.cumsum(-1) == 1)).sum(1)  # [B, robots]: each target to the first robot on it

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
        """χ: closer to the next target, or to the vessel once every target is visited. With two
        targets left the next one is the first of the shorter tour (Appendix B); otherwise, and with
        more targets, it is the nearest one left (several robots: each robot's χ as if alone on the
        team's targets)."""
        if pos.dim() == 2:  # one robot: [B, 2] → a robot axis of 1
            return self.progress(pos[:, None], attempted[:, None], action[:, None], vessel, entering[:, None])[:, 0]
        t, act = self.targets[:, None], self.active[:, None]  # [B, 1, T, 2], [B, 1, T]
        n_active = self.active.sum(-1)[:, None]  # [B, 1]
        nearer = closer(attempted[:, :, None], pos[:, :, None], t)  # [B, robots, T]
        d = sq_distance(pos[:, :, None], t).masked_fill(~act, 4 * self.cfg.N**2)
        nearest = act & (d == d.min(-1, keepdim=True).values)
        toward_target = (n_active > 0) & (nearer & nearest).any(-1)
        if self.cfg.n_targets == 2:
            d_robot = distance(pos[:, :, None], t)  # [B, robots, 2]
            d_vessel = distance(self.targets, vessel[:, None])[:, None]  # [B, 1, 2]
            # Visiting i first is shorter: ‖x−t_i‖ + ‖t_j−x_v‖ < ‖x−t_j‖ + ‖t_i−x_v‖ (t_i–t_j cancels).
            first = d_robot + d_vessel.flip(-1) < d_robot.flip(-1) + d_vessel
            toward_target = torch.where(n_active == 2, (nearer & first).any(-1), toward_target)
        none_left = (n_active == 0) & closer(attempted, pos, vessel[:, None])
        return toward_target | none_left

    def waypoints(self):
        return self.targets

    def plan_field(self, fields, here, waypoints):
        """Per robot: the first target of the shorter visiting order while both are left, else the
        nearest target left, then the vessel."""
        B, L, active = self.B, here.shape[1], self.active
        cells = fields.shape[-1]
        to_goal = fields.permute(1, 0, 2).gather(2, here[:, None].expand(B, fields.shape[0], L))  # [B, 1 + T, L]
        if active.shape[1] == 2:
            at = lambda f, cell: f.gather(1, cell)  # noqa: E731
            # tour cost via t0 then t1, and via t1 then t0
            c01 = to_goal[:, 1] + at(fields[2], waypoints[:, :1]) + at(fields[0], waypoints[:, 1:])
            c10 = to_goal[:, 2] + at(fields[1], waypoints[:, 1:]) + at(fields[0], waypoints[:, :1])
            first = torch.where(active.all(-1, keepdim=True), (c10 < c01).long(), active[:, 1:].long())
        else:
            to_target = to_goal[:, 1:].transpose(1, 2).masked_fill(~active[:, None], torch.iinfo(fields.dtype).max)
            first = to_target.argmin(-1)  # [B, L]
        target_field = fields[1:].permute(1, 0, 2).gather(1, first[..., None].expand(B, L, cells))
        return torch.where(active.any(-1)[:, None, None], target_field, fields[0][:, None])

    def stage(self, pos):
        return (~self.active).sum(-1).float() / self.cfg.n_targets
