"""experiments/delivered_blocks.py replays a run's own test episodes: its figures are the ones the
evaluation records now, and a replay that is not the run's evaluation is refused, writing nothing."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from _helpers import experiment_script

pytestmark = pytest.mark.e2e

delivered_blocks = experiment_script("delivered_blocks")


def test_replay_gives_the_runs_own_evaluation_figures(smoke_run, tmp_path):
    src, _ = smoke_run("cjcc_debris")
    ev = json.loads((src / "results.json").read_text())["evaluation"]
    out = tmp_path / "delivered_blocks.json"
    delivered_blocks.main([str(src), "--out", str(out)])
    r = json.loads(out.read_text())
    assert r["n_step_identical"] and r["episodes"] == ev["episodes"]
    for key in ("robot_block_share", "robot_block_information", "heatmap_blocks_by_robot_block"):
        assert r[key] == ev[key], key


def test_a_replay_that_is_not_the_runs_evaluation_is_refused(smoke_run, tmp_path):
    src, _ = smoke_run("cjcc_debris")
    run_dir = tmp_path / "run"
    shutil.copytree(src, run_dir)
    n_step = np.load(run_dir / "n_step_test.npy")
    n_step[0] = n_step[0] - 1 if n_step[0] > 1 else 2
    np.save(run_dir / "n_step_test.npy", n_step)
    out = run_dir / "delivered_blocks.json"
    with pytest.raises(SystemExit, match=r"\(1 of \d+ test episodes' N_step differ from n_step_test.npy\); nothing written"):
        delivered_blocks.main([str(run_dir), "--out", str(out)])
    assert not out.exists()


def test_refuses_the_oracle_channel(smoke_run):
    src, _ = smoke_run("oc_debris")
    with pytest.raises(ValueError, match="the oracle channel sends no blocks"):
        delivered_blocks.delivered_blocks(src)
