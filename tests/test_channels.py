"""The collision channel (DJCC), slot by hand, on both step backends: a block is delivered iff
exactly one buoy talks; two or more collide, and each collision is counted."""

from __future__ import annotations

import pytest
import torch
from _helpers import do_step, make_env

pytestmark = pytest.mark.usefixtures("step_backend")  # each test on the fused and on the tensor step


@pytest.mark.parametrize("talkers, delivered", [((), False), ((0,), True), ((0, 1), False), (tuple(range(9)), False)])
def test_a_block_arrives_iff_exactly_one_buoy_talks(talkers, delivered):
    env = make_env("debris", "distributed", B=1, seed=0, K_p=1)
    td = env.reset()
    action = torch.zeros(1, env.G, dtype=torch.long)
    action[0, list(talkers)] = 1
    out, _ = do_step(env, td, 3, action)  # DOWN: the robot stays in the bottom rows
    episode = {k: int(out["next", "episode", k]) for k in ("transmissions", "collisions", "deliveries")}
    assert episode == {"transmissions": len(talkers), "collisions": int(len(talkers) >= 2),
                       "deliveries": int(delivered)}
    aoi = out["next", "robot", "observation"][0, 1].flatten()
    fov = set(env.grid.fov_cells[env.grid.cell_id(env.pos)][0].tolist())
    for buoy in talkers or (0,):  # buoy g sends its own block g
        unseen = [c for c in env.grid.block_cells[buoy].tolist() if c not in fov]
        assert unseen, "the block must hold cells the robot does not see itself"
        assert ((aoi[unseen] == 0).all() if delivered else (aoi[unseen] == env.cfg.aoi_max).all()), (buoy, talkers)
