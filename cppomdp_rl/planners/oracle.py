"""The oracle planner: a robot that knows the true map every slot and re-plans a shortest path.

It reads the simulator's state (privileged information no learned robot has) and, every slot,
computes BFS distance fields on the current map — batched over grids and goals — then takes the
move that descends the field toward its next goal, which the task gives (`Scenario.plan_field`:
for data muling the first node of the shorter visiting order). A move off the map or into an obstacle leaves the robot where it
is, so it costs the field at the robot's own cell: at its goal the planner stays instead of
stepping away and back. Among equally short moves it takes the one toward the vessel's row
(then the fixed move order): progress toward the vessel survives drift, sideways alignment with an
opening or a target that will move does not.

It is a greedy shortest-path re-planner, not an optimal policy: drift is not anticipated, and a
learned robot can beat it.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase

from ..envs.cppomdp_env import CPPOMDPEnv
from ..envs.grid import OBSTACLE

FAR = 10_000


def distance_fields(free: torch.Tensor, goals: torch.Tensor) -> torch.Tensor:
    """Shortest 4-neighbour path lengths [B, N, N] to the goal cell ids [B] over `free` [B, N, N]."""
    B, N, _ = free.shape
    dist = torch.full((B, N * N), FAR, dtype=torch.long, device=free.device)
    dist = dist.scatter(1, goals[:, None], 0).view(B, N, N)
    for _ in range(N * N):
        p = F.pad(dist, (1, 1, 1, 1), value=FAR)
        # chained minimum: amin over a stacked leading dim is ~100x slower on CPU
        nb = torch.minimum(torch.minimum(p[:, 1:-1, 2:], p[:, 1:-1, :-2]), torch.minimum(p[:, 2:, 1:-1], p[:, :-2, 1:-1])) + 1
        new = torch.where(free, torch.minimum(dist, nb), dist)
        if torch.equal(new, dist):
            break
        dist = new
    return dist


class OraclePlanner(TensorDictModuleBase):
    in_keys = [("robot", "observation")]
    out_keys = [("robot", "action")]

    def __init__(self, env: CPPOMDPEnv):
        super().__init__()
        self.env = env

    def goals(self) -> torch.Tensor:
        """[B, 1 + T] cell ids: the vessel, then the task's waypoints (all points a plan may route through)."""
        env = self.env
        pts = [env.vessel[:, None]]
        waypoints = env.scenario.waypoints()
        if waypoints is not None:
            pts.append(waypoints)
        return env.grid.cell_id(torch.cat(pts, 1))

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        env, grid = self.env, self.env.grid
        B, N = env.B, env.cfg.N
        pos = env.pos.view(B, -1, 2)  # [B, robots, 2]: each robot plans alone on the team's targets
        goals = self.goals()
        n_goals = goals.shape[1]
        free = (env.map.view(B, N, N) != OBSTACLE).repeat(n_goals, 1, 1)
        fields = distance_fields(free, goals.T.reshape(-1)).view(n_goals, B, N * N)
        here = grid.cell_id(pos)
        goal = env.scenario.plan_field(fields, here, goals[:, 1:])  # [B, robots, N*N]: where to head now
        nxt = pos[:, :, None, :] + grid.moves  # [B, robots, 4, 2]
        free_cells = env.map != OBSTACLE
        moves = grid.inside(nxt) & free_cells.gather(1, grid.cell_id(nxt.clamp(0, N - 1)).flatten(1)).view(nxt.shape[:-1])
        lands = torch.where(moves[..., None], nxt, pos[:, :, None, :])  # a blocked move stays put
        cost = goal.gather(2, grid.cell_id(lands))
        rows_to_vessel = (lands[..., 1] - env.vessel[:, None, None, 1]).abs()
        key = cost * (N + 1) + rows_to_vessel  # path length first, then the vessel's row
        action = key.argmin(-1)  # then the first minimum: fixed move order
        tensordict.set(("robot", "action"), action.view(env.pos.shape[:-1]))
        return tensordict


class RandomRobot(TensorDictModuleBase):
    """Uniformly random moves: the no-skill reference."""

    in_keys = [("robot", "observation")]
    out_keys = [("robot", "action")]
    stochastic = True  # draws per grid: run on every grid (training/evaluation.OnLiveGrids)

    def __init__(self, seed: int = 0):
        super().__init__()
        self.seed, self.generator = seed, None

    def forward(self, tensordict):
        obs = tensordict.get(("robot", "observation"))
        if self.generator is None or self.generator.device != obs.device:
            self.generator = torch.Generator(device=obs.device)
            self.generator.manual_seed(self.seed)
        tensordict.set(("robot", "action"), torch.randint(4, obs.shape[:1], generator=self.generator, device=obs.device))
        return tensordict
