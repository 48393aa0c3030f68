"""experiments/sender_q_gap.py reads the buoys' own action values: the greedy buoy transmits exactly
where its Q(transmit) - Q(silent) gap is positive."""

from __future__ import annotations

import shutil

import pytest

from cppomdp_rl.training import checkpoint
from _helpers import experiment_script

pytestmark = pytest.mark.e2e

sender_q_gap = experiment_script("sender_q_gap")


def test_gap_sign_is_the_greedy_choice(smoke_run, tmp_path):
    """Buoys 0-3 of a smoke run are made to prefer transmitting (their transmit bias raised): the
    script must see exactly those four buoys' gaps positive, and the greedy buoys transmit there."""
    src, _ = smoke_run("djcc_debris")
    run_dir = tmp_path / "run"
    shutil.copytree(src, run_dir)
    state = checkpoint.load(run_dir / "checkpoints" / "policy.pt")
    bias = state["sensors"]["module.0.module.head.params.2.bias"]  # [G, 2]: silent, transmit per buoy
    bias[:4, 1] += 1e3
    checkpoint.save(run_dir / "checkpoints" / "policy.pt", state)

    r = sender_q_gap.q_gaps(run_dir, num_envs=32, slots=40, seed=3)
    assert r["buoys"] == 9 and r["decisions"] >= 32  # at least the first slot of every grid
    gaps = r["per_buoy_gap_mean"]
    assert min(gaps[:4]) > 100 and max(gaps[4:]) < 100
    assert r["transmit_preferred"] >= 4 / 9
    assert r["transmit_preferred"] == pytest.approx(r["greedy_transmitted"], abs=1e-9)
    assert r["gap_max"] >= r["gap_p95"] >= r["gap_median"]


def test_refuses_runs_without_learned_buoys(smoke_run):
    run_dir, _ = smoke_run("cjcc_debris")
    with pytest.raises(ValueError, match="'cjcc' run"):
        sender_q_gap.q_gaps(run_dir, num_envs=4, slots=2)
