"""The belief planner: a hand-written robot that plans on what a learned robot sees.

It reads the robot's observation only — belief M̂, AoI Δ, its own and the vessel's position —
plus how many targets are left (a robot with memory would know; SPEC's memoryless observation
does not say, unless `env.targets_left_in_obs`). Every slot it picks a goal and takes a shortest
step toward it on its belief (unknown cells are assumed passable, believed obstacles are not):

- targets left and a target in its belief: the believed target with the smallest
  path length + `staleness` × Δ (an old sighting has probably drifted away);
- targets left and none believed: search — the cell with the largest Δ − path length
  (unknown cells carry the AoI cap), i.e. the nearest long-unseen part of the map;
- otherwise the vessel.

With a channel's deliveries as its only news this measures what that channel's information
buys a sensible planner, with no training involved: its gap to the oracle planner is a price of
partial information, and a learned robot far behind it (partial-information muling at
`budget=laptop`) is short of learning, not of information. It is not optimal: a learned robot
can beat it (CJCC debris). Written by hand because it is the experiment's instrument, not a
learner; batched over grids like the oracle planner (BFS fields, no loop).

In a team (env.n_robots > 1) every robot plans alone on its own belief and AoI, as the oracle
planner's robots do on the true map: its own cell is the one marked 1, teammates (2) are not
avoided, and it only moves (robots that may send, env.robots_send="learned", never do).
"""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase

from ..envs.cppomdp_env import CPPOMDPEnv
from ..envs.grid import OBSTACLE, TARGET
from .oracle import distance_fields


class BeliefPlanner(TensorDictModuleBase):
    in_keys = [("robot", "observation")]
    out_keys = [("robot", "action")]

    def __init__(self, env: CPPOMDPEnv, staleness: float = 0.2):
        super().__init__()
        if not staleness >= 0:
            raise ValueError(f"staleness={staleness!r} is invalid: must be >= 0")
        self.env, self.staleness = env, float(staleness)

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        env, grid = self.env, self.env.grid
        obs = tensordict.get(("robot", "observation"))  # [B, 4, N, N] uint8; a team's [B, L, 4, N, N]
        lead, N = obs.shape[:-3], obs.shape[-1]
        obs = obs.reshape(-1, *obs.shape[-3:])  # a team's robots as rows: each plans alone
        belief, aoi = obs[:, 0].flatten(1), obs[:, 1].flatten(1).float()
        here = (obs[:, 2] == 1).flatten(1).to(torch.uint8).argmax(-1)  # its own cell (a teammate's is 2)
        vessel = (obs[:, 3] > 0).flatten(1).to(torch.uint8).argmax(-1)  # > 1 with the count of targets left
        passable = obs[:, 0] != OBSTACLE
        from_here = distance_fields(passable, here).flatten(1).float()  # path lengths from the robot
        left = env.scenario.remaining() > 0  # the count only, never the targets' positions
        left = left.repeat_interleave(obs.shape[0] // left.shape[0])  # the team's count, for each robot

        seen = belief == TARGET
        far = torch.finfo(torch.float32).max
        target_cost = torch.where(seen, from_here + self.staleness * aoi, far)
        search_score = aoi - from_here
        goal = torch.where(seen.any(-1), target_cost.argmin(-1), search_score.argmax(-1))
        goal = torch.where(left, goal, vessel)

        to_goal = distance_fields(passable, goal).flatten(1)
        pos = torch.stack([here % N, here // N], -1)
        nxt = pos[:, None, :] + grid.moves[None]  # [B, 4, 2]
        cost = to_goal.gather(1, grid.cell_id(nxt.clamp(0, N - 1)))
        cost = torch.where(grid.inside(nxt), cost, to_goal.max() + 1)
        tensordict.set(("robot", "action"), cost.argmin(-1).reshape(lead))  # first minimum: fixed tie-break order
        return tensordict
