"""Geometry of the N×N grid, shared by the simulator, the channels and the planner.

Coordinates are 0-indexed: column x = 0..N-1 (left→right), row y = 0..N-1 (bottom→top), cell id
y*N + x, and image tensors are indexed [..., y, x]. Every per-position quantity (field of view,
one-hot, block membership) is a precomputed table so that the step only gathers.
"""

from __future__ import annotations

import torch

# Map cell values, shared by the true map M and the belief M̂.
UNKNOWN, FREE, OBSTACLE, TARGET = 0, 1, 2, 3

# Robot actions in the paper's order: (1,0), (-1,0), (0,1), (0,-1) as (dx, dy).
MOVES = ((1, 0), (-1, 0), (0, 1), (0, -1))


class Grid:
    def __init__(self, N: int, blocks_per_side: int, v_l: float, device: torch.device):
        self.N, self.device = N, device
        ys, xs = torch.meshgrid(torch.arange(N, device=device), torch.arange(N, device=device), indexing="ij")
        self.xs = xs  # [N, N] column index of each cell
        cells = torch.stack([xs.flatten(), ys.flatten()], -1)  # [N*N, 2], cell id -> (x, y)
        d2 = ((cells[:, None, :] - cells[None, :, :]) ** 2).sum(-1).float()  # [N*N, N*N]
        self.fov = (d2 <= v_l * v_l + 1e-9).view(N * N, N, N)  # fov[c] = cells seen from c
        # The same field of view as a padded list of cell ids per position, so the step scatters
        # O(|FOV|) values instead of masking all N*N cells; padding repeats the centre cell.
        n_fov = int(self.fov.flatten(1).sum(-1).max())
        order = torch.sort(self.fov.flatten(1).to(torch.uint8), dim=1, descending=True, stable=True).indices
        seen = order[:, :n_fov]
        valid = self.fov.flatten(1).gather(1, seen)
        self.fov_cells = torch.where(valid, seen, torch.arange(N * N, device=device)[:, None])  # [N*N, F]
        b = N // blocks_per_side
        block_of_cell = (ys // b) * blocks_per_side + (xs // b)  # [N, N], row-major from bottom-left
        C = blocks_per_side**2
        self.block_of_cell = block_of_cell.flatten()  # [N*N] cell id -> its block
        self.blocks = block_of_cell[None] == torch.arange(C, device=device)[:, None, None]  # [C, N, N]
        self.block_cells = self.blocks.flatten(1).nonzero()[:, 1].contiguous().view(C, b * b)  # [C, b*b] cell ids
        centres = torch.stack(
            [(torch.arange(C, device=device) % blocks_per_side) * b + (b - 1) / 2,
             (torch.arange(C, device=device) // blocks_per_side) * b + (b - 1) / 2], -1
        )
        self.block_centres = centres.float()  # [C, 2] (x, y)
        self.moves = torch.tensor(MOVES, device=device)  # [4, 2]

    def cell_id(self, pos: torch.Tensor) -> torch.Tensor:
        return pos[..., 1] * self.N + pos[..., 0]

    def inside(self, pos: torch.Tensor) -> torch.Tensor:
        return ((pos >= 0) & (pos < self.N)).all(-1)


def drift_cdf(N: int, power: float, device: torch.device | str = "cpu") -> torch.Tensor:
    """[prev, next] float64 CDF of P(z' = z) ∝ (N - |z - z_prev|)^power; a ValueError naming
    env.drift_power where N^power overflows (inf / inf would be a NaN table: every draw column 0)."""
    z = torch.arange(N, device=device, dtype=torch.float64)
    w = (N - (z[None, :] - z[:, None]).abs()) ** power
    cdf = (w / w.sum(-1, keepdim=True)).cumsum(-1)
    if not bool(torch.isfinite(cdf).all()):
        raise ValueError(f"env.drift_power={power!r} is invalid: the drift table is not finite for N={N} "
                         f"(N**drift_power overflows)")
    cdf[:, -1] = 1.0 + 1e-6  # guard the float round-off at the top end
    return cdf


class DriftSampler:
    """Draws z' with P(z' = z) ∝ (N - |z - z_prev|)^power, per coordinate, by inverse CDF."""

    def __init__(self, N: int, power: float, device: torch.device):
        self.cdf = drift_cdf(N, power, device).float()

    def __call__(self, prev: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        u = torch.rand(prev.shape, generator=generator, device=prev.device)
        rows = self.cdf[prev.flatten()]  # [n, N]
        return torch.searchsorted(rows, u.flatten()[:, None], right=True).view(prev.shape).clamp_(max=self.cdf.shape[0] - 1)
