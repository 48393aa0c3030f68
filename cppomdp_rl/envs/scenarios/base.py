"""What a task must provide to the simulator: its moving map, its progress indicator χ and its goal.

One task = one file = one class batched over the env dimension (as in VMAS). The simulator
(`cppomdp_env.py`) owns the robot, the belief, the AoI and the channel; a scenario owns only what
is specific to the task: walls or targets, how they drift, and when the robot makes progress.
"""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING

import torch

from ..grid import DriftSampler, Grid

if TYPE_CHECKING:  # envs/config.py validates against the registry of scenarios: no import at run time
    from ..config import EnvConfig


class Scenario(abc.ABC):
    name: str = ""
    # The task state's tensors, each [B, ...]: what a counterfactual replay copies (CPPOMDPEnv.snapshot).
    STATE: tuple[str, ...] = ()

    def __init__(self, cfg: EnvConfig, grid: Grid, batch: int):
        self.cfg, self.grid, self.B = cfg, grid, batch
        self.device = grid.device
        self.drifter = DriftSampler(cfg.N, cfg.drift_power, grid.device)

    @classmethod
    def check(cls, cfg: EnvConfig) -> tuple[str, str] | None:
        """What is wrong with `cfg` for this task, as (env key, what it must be); None: nothing."""
        return None

    @abc.abstractmethod
    def reset(self, rows: torch.Tensor, robot: torch.Tensor, generator: torch.Generator) -> None:
        """Draws a fresh task state for the env rows `rows` (a LongTensor); `robot` is [B, 2]."""

    @abc.abstractmethod
    def drift(self, mask: torch.Tensor, generator: torch.Generator) -> None:
        """Resamples the moving parts of the map where `mask` [B] is True (a dynamics slot)."""

    @abc.abstractmethod
    def true_map(self, robot_cell: torch.Tensor) -> torch.Tensor:
        """The true map M [B, N*N] (uint8 cell codes, flat cell ids) for the current task state;
        `robot_cell` [B] (a team's: [B, L]) are the robots' cell ids."""

    @abc.abstractmethod
    def progress(self, pos, attempted, action, vessel, entering) -> torch.Tensor:
        """χ(s(k), a(k)) [B] bool from the state at slot k and the attempted move.

        `entering` [B] is M_k at the attempted cell (UNKNOWN where the move leaves the map). With a
        team (TeamEnv) `pos`, `attempted` [B, L, 2] and `action`, `entering` [B, L] give χ [B, L]:
        each robot's own, on the team's task state.
        """

    def visit(self, pos: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """Marks as visited the targets that share the robot's cell (rows where `mask`); a team's
        `pos` [B, L, 2] and `mask` [B, L]: any of its robots. Returns, shaped as `mask` (long), how
        many targets each robot visited now (a target two robots reach at once counts for the first)."""
        return torch.zeros_like(mask, dtype=torch.long)

    def remaining(self) -> torch.Tensor:
        """[B] long: targets still to visit (0 for a task without targets)."""
        return torch.zeros(self.B, dtype=torch.long, device=self.device)

    def complete(self) -> torch.Tensor:
        """[B] bool: every target visited, so reaching the vessel ends the mission."""
        return self.remaining() == 0

    @abc.abstractmethod
    def stage(self, pos: torch.Tensor) -> torch.Tensor:
        """[B] float in [0, 1]: how far the mission has advanced (for sigma_schedule='progress')."""

    # ---- what a planner that knows the true map heads for (planners/oracle.py)
    def waypoints(self) -> torch.Tensor | None:
        """[B, T, 2] the points a plan may route through before the vessel (muling's targets);
        None: the plan heads straight for the vessel."""
        return None

    def plan_field(self, fields: torch.Tensor, here: torch.Tensor, waypoints: torch.Tensor) -> torch.Tensor:
        """[B, robots, N*N] the distance field each robot descends now. `fields` [1 + T, B, N*N] are
        the path lengths to the vessel, then to each waypoint; `here` [B, robots] the robots' cell
        ids; `waypoints` [B, T] the waypoints' cell ids."""
        return fields[0][:, None].expand(-1, here.shape[1], -1)


# Points are [..., 2] (x, y). The helpers split coordinates before broadcasting: a broadcast over
# a middle dimension with a trailing dimension of 2 takes PyTorch's slow path (10x on CPU).
def sq_distance(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    dx, dy = a[..., 0] - b[..., 0], a[..., 1] - b[..., 1]
    return dx * dx + dy * dy


def closer(attempted: torch.Tensor, pos: torch.Tensor, goal: torch.Tensor) -> torch.Tensor:
    """True where the attempted move reduces the Euclidean distance to `goal`."""
    return sq_distance(attempted, goal) < sq_distance(pos, goal)


def distance(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    # The square root in float64, then float32: correctly rounded, as the fused step's sqrtf is.
    # ATen's float32 sqrt on the CPU can be one ulp off (sqrt(162) on AVX2), which flips the tour
    # comparison of Muling.progress where the two tours tie exactly (e.g. 2√2 + 8√2 = √2 + 9√2).
    return sq_distance(a, b).double().sqrt().float()


def same_cell(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    return (a[..., 0] == b[..., 0]) & (a[..., 1] == b[..., 1])
