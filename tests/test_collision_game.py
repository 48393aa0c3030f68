"""The one-slot collision game (cppomdp_rl/envs/collision_game.py) and its committed study
(experiments/collision_game.py): rewards on hand-made actions, bad keys, the page, one row again."""

from __future__ import annotations

import json

import pytest
import torch

from cppomdp_rl.envs.collision_game import CollisionGame
from cppomdp_rl.training.collision_game import train_on_game
from _helpers import experiment_script

study = experiment_script("collision_game", "collision_game_study")


def test_rewards_on_hand_made_actions():
    game = CollisionGame(n_buoys=3, holders="own", base=10.0, value=1.0, eta=0.5)
    holder = torch.tensor([[True, False, False]] * 4)
    action = torch.tensor([[1, 0, 0],    # the holder alone: delivered
                           [0, 1, 0],    # a non-holder alone: nothing to deliver
                           [1, 1, 0],    # a collision of two
                           [0, 0, 0]])   # silence
    assert game.team_reward(action, holder).tolist() == [11.0, 10.0, 9.0, 10.0]
    window = game.buoy_rewards(action, holder, "window")
    assert window.tolist() == [[11, 11, 11], [10, 10, 10], [-0.5, -0.5, 10], [10, 10, 10]]
    # difference: the team's reward less the same slot with that buoy silent, transmitters only
    diff = game.buoy_rewards(action, holder, "difference")
    assert diff.tolist() == [[1, 0, 0], [0, 0, 0], [-1, -2, 0], [0, 0, 0]]


def test_shared_holders_see_the_block_everywhere_and_bad_keys_are_named():
    obs, holder = CollisionGame(n_buoys=4, holders="shared").draw(5, torch.Generator().manual_seed(0))
    assert bool(holder.all()) and bool((obs[..., 4, 0, 0] == 3).all())
    obs, holder = CollisionGame(n_buoys=4, holders="own").draw(50, torch.Generator().manual_seed(0))
    assert holder.sum(-1).tolist() == [1] * 50 and bool(((obs[..., 4, 0, 0] == 3) == holder).all())
    with pytest.raises(ValueError, match="holders='both'"):
        CollisionGame(holders="both")
    with pytest.raises(ValueError, match="n_buoys=1"):
        CollisionGame(n_buoys=1)
    with pytest.raises(ValueError, match="credit='team'"):
        CollisionGame().buoy_rewards(torch.zeros(1, 2, dtype=torch.long), torch.ones(1, 2, dtype=torch.bool), "team")


@pytest.mark.results
def test_committed_page_is_what_the_study_writes():
    results = json.loads(study.RESULTS.read_text())
    assert study.PAGE.read_text() == study.page(results), "stale: run `python experiments/collision_game.py --page`"
    assert {(r["buoys"], r["holders"], r["eta"], r["eps"], r["batches"]) for r in results["rows"]} == \
        {(n, h, eta, eps, b) for n, h, eta, eps, _, b, _ in study.CASES}


@pytest.mark.results
def test_a_committed_row_comes_out_again():
    """The two-buoy shared-holder VDN row at seed 0: training is deterministic for a seed, up to the
    CPU's float kernels, so the greedy schedule must be the committed one."""
    row = next(r for r in json.loads(study.RESULTS.read_text())["rows"]
               if (r["buoys"], r["holders"], r["eta"], r["learner"]) == (2, "shared", 0.5, "vdn"))
    out = train_on_game(CollisionGame(n_buoys=2, holders="shared", eta=0.5), "vdn", "window", seed=0,
                        batches=row["batches"])
    assert abs(out["delivered"] - row["seeds"][0]["delivered"]) <= 0.02, (out, row["seeds"][0])
    assert out["sender_share"] == row["seeds"][0]["sender_share"]
