"""The committed runs (experiments/results/<study>/) are reproducible: a committed policy evaluated
on fresh test grids (a new seed) gives its committed N_step figures within sampling error."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cppomdp_rl.cli.evaluate import EvaluateConfig, run

pytestmark = pytest.mark.results

RESULTS = Path(__file__).resolve().parents[1] / "experiments" / "results"


@pytest.mark.parametrize("setting", ["reproduce/oc_debris_s0", "reproduce/cjcc_debris_s0", "reproduce/djcc_debris_s0",
                                     "reproduce_hour/cjcc_debris_s1",
                                     "longer_budget/cjcc_muling_s0_6k_targets_left",
                                     "djcc_exploration/aloha_explore_eps0.2-0.01_s2"])
def test_committed_policy_reproduces_its_figures_on_new_test_grids(setting):
    run_dir = RESULTS / setting
    committed = json.loads((run_dir / "results.json").read_text())["evaluation"]
    fresh = run(EvaluateConfig(run_dir=str(run_dir), n_test=2000, num_envs=500, seed=777))
    # 2 000 episodes: the success rate's standard error is <= 1.1 points, the median's a few slots
    assert abs(fresh["success_rate"] - committed["success_rate"]) < 0.04, (fresh["success_rate"], committed["success_rate"])
    assert abs(fresh["n_step_p50"] - committed["n_step_p50"]) <= 4, (fresh["n_step_p50"], committed["n_step_p50"])
    assert abs(fresh["n_step_mean"] - committed["n_step_mean"]) < 3.0, (fresh["n_step_mean"], committed["n_step_mean"])
    # and the channel use (DJCC: silent buoys in the reproduction, a talking one in djcc_exploration)
    for key in ("transmissions_per_comm_slot", "collisions_per_comm_slot"):
        assert abs(fresh[key] - committed[key]) < 0.05, (key, fresh[key], committed[key])
