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
        if env.cfg.n_robots != 1:
            raise ValueError(f"the belief planner drives one robot: env.n_robots={env.cfg.n_robots} needs the oracle "
                             "planner or a learned team")
        self.env, self.staleness = env, float(staleness)

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        env, grid = self.env, self.env.grid
        obs = tensordict.get(("robot", "observation"))  # [B, 4, N, N] uint8
        N = obs.shape[-1]
        belief, aoi = obs[:, 0].flatten(1), obs[:, 1].flatten(1).float()
        here = obs[:, 2].flatten(1).argmax(-1)
        vessel = obs[:, 3].flatten(1).argmax(-1)
        passable = obs[:, 0] != OBSTACLE
        from_here = distance_fields(passable, here).flatten(1).float()  # path lengths from the robot
        left = env.scenario.remaining() > 0  # the count only, never the targets' positions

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
        tensordict.set(("robot", "action"), cost.argmin(-1))  # first minimum: fixed tie-break order
        return tensordict
