"""experiments/robot_behaviour.py counts what a robot does: a robot made to always push up is seen
pushing up against the top edge; the oracle planner in its place never pushes and always finishes."""

from __future__ import annotations

import shutil

import pytest

from cppomdp_rl.training import checkpoint
from _helpers import experiment_script

pytestmark = pytest.mark.e2e

robot_behaviour = experiment_script("robot_behaviour")


def test_a_robot_that_always_pushes_up_is_counted_as_such(smoke_run, tmp_path):
    src, _ = smoke_run("cc_muling")
    run_dir = tmp_path / "run"
    shutil.copytree(src, run_dir)
    state = checkpoint.load(run_dir / "checkpoints" / "policy.pt")
    head_bias = [k for k, v in state["robot"].items() if k.endswith("bias") and v.shape == (4,)][-1]
    state["robot"][head_bias][2] += 1e4  # action 2 = +y, whatever the observation
    checkpoint.save(run_dir / "checkpoints" / "policy.pt", state)

    r = robot_behaviour.behaviour(run_dir, "learned", num_envs=40, seed=3)
    assert r["slots_in_place_by_action"]["+y"] == 1.0 and r["slots_in_place_top_row"] == 1.0
    # straight up from the bottom row: 12 cells, then 100 - 11 slots against the edge; it finishes
    # only if both targets happen to drift onto it and it stands on the vessel
    assert r["distinct_cells_mean"] == pytest.approx(12, abs=0.5)
    assert r["slots_in_place_mean"] == pytest.approx(89, abs=3)
    assert r["success"] <= 0.1 and sum(r["failed_with_targets_left"]) == round(40 * (1 - r["success"]))

    oracle = robot_behaviour.behaviour(run_dir, "oracle", num_envs=40, seed=3)
    assert oracle["success"] == 1.0 and oracle["slots_in_place_mean"] == 0.0
    assert sum(oracle["failed_with_targets_left"]) == 0
