"""Every experiment of the paper (5 strategies × 2 scenarios) and the NC floor runs end to end on the smoke budget and
writes everything a user is told to look at; one of them through the real command line."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import torch
from _pipeline import EVAL_KEYS, EXPERIMENTS, JCC, RUN_OUTPUTS, assert_same_weights, cli, policy_weights, smoke_cfg

from cppomdp_rl.config import TrainConfig
from cppomdp_rl.studies.config import StudyRunConfig
from cppomdp_rl.training.run import load_run_config

pytestmark = pytest.mark.e2e

CHANNEL = {"cjcc": "centralized", "djcc": "distributed", "cc": "centralized", "rc": "centralized", "oc": "oracle",
           "nc": "distributed"}
PNG = b"\x89PNG\r\n\x1a\n"


def check_run(run_dir, experiment: str) -> dict:
    strategy, scenario = experiment.split("_")
    cfg = smoke_cfg(experiment)
    b, K = cfg.budget, cfg.env.K

    for rel in RUN_OUTPUTS:
        assert (run_dir / rel).is_file() and (run_dir / rel).stat().st_size > 0, f"{rel} missing or empty"
    for fig in ("n_step_boxplot", "heatmaps", "training_curve"):
        assert (run_dir / "figures" / f"{fig}.png").read_bytes()[:8] == PNG, fig
    assert list((run_dir / "tensorboard").rglob("events.out.tfevents.*")), "no TensorBoard event file"
    assert load_run_config(run_dir, schema=StudyRunConfig) == cfg, "config.yaml does not reload to the config that ran"
    own = load_run_config(run_dir)  # read as a run's own config: the study section left out
    assert type(own) is TrainConfig and not hasattr(own, "study") and own.seed == cfg.seed

    r = json.loads((run_dir / "results.json").read_text())
    assert (r["experiment"], r["scenario"], r["strategy"], r["seed"]) == (experiment, scenario, strategy, 0)
    assert r["config"]["env"]["task"] == scenario and r["config"]["env"]["channel"] == CHANNEL[strategy]
    assert r["config"]["budget"]["name"] == "smoke"
    assert r["machine"]["cpu"] and r["machine"]["torch"] == torch.__version__  # runs differ across CPUs
    for group in ("robot", "sensors"):  # conf/learner/tuned/smoke.yaml (budget=smoke), not learner/dqn.yaml's
        assert (r["config"][group]["batch_size"], r["config"][group]["warmup"]) == (32, 64), group
    assert r["config"]["strategy"]["learn_sensors"] == (strategy in JCC)

    tags = ["r1_robot", "r1_sensors", "r2_robot"] if strategy in JCC else ["r1_robot"]  # smoke: n_rounds = 1
    assert [p["tag"] for p in r["phases"]] == tags
    batch = b.num_envs * b.frames_per_env
    for p in r["phases"]:
        want = b.robot_episodes if p["group"] == "robot" else b.sensor_episodes
        assert p["episodes"] >= want, p
        assert p["env_steps"] > 0 and p["env_steps"] % batch == 0, p
        assert p["wall_s"] > 0, p
        if p["group"] == "robot":
            assert p["robot_slots"] == p["env_steps"]
            assert p["env_steps"] >= p["episodes"]  # an episode lasts at least one slot
        else:  # one sensor step is one communication decision: up to K_p robot slots
            assert p["env_steps"] < p["robot_slots"] <= p["env_steps"] * cfg.env.K_p

    for name in ("evaluation", "oracle_planner"):
        ev = r[name]
        for k in EVAL_KEYS:
            assert isinstance(ev[k], float) and math.isfinite(ev[k]), (name, k, ev.get(k))
        assert ev["episodes"] == b.n_test
        assert 1 <= ev["n_step_p5"] <= ev["n_step_p25"] <= ev["n_step_p50"] <= ev["n_step_p75"] <= ev["n_step_p95"] <= K
        assert 0 <= ev["success_rate"] <= 1 and 0 <= ev["collisions_per_comm_slot"] <= 1
        if CHANNEL[strategy] == "centralized":  # one block per communication slot, never a collision
            assert ev["transmissions_per_comm_slot"] == 1.0 and ev["collisions_per_comm_slot"] == 0.0
        elif CHANNEL[strategy] == "oracle":
            assert ev["transmissions_per_comm_slot"] == 0.0 and ev["collisions_per_comm_slot"] == 0.0
        elif strategy == "nc":  # every buoy silent: nothing sent, nothing delivered
            assert ev["transmissions_per_comm_slot"] == 0.0 and ev["collisions_per_comm_slot"] == 0.0
        else:
            assert 0 <= ev["transmissions_per_comm_slot"] <= cfg.env.G
    heat = np.asarray(r["evaluation"]["heatmap_visits"])
    assert heat.shape == (cfg.env.N, cfg.env.N) and heat.sum() == pytest.approx(1.0)

    n_step = np.load(run_dir / "n_step_test.npy")
    assert n_step.shape == (b.n_test,) and n_step.min() >= 1 and n_step.max() <= K
    assert n_step.mean() == pytest.approx(r["evaluation"]["n_step_mean"])
    assert np.median(n_step) == pytest.approx(r["evaluation"]["n_step_p50"])

    policy = policy_weights(run_dir)
    assert set(policy) == {"format", "robot"} | ({"sensors"} if strategy in JCC else set())
    last = torch.load(run_dir / "checkpoints" / "last.pt", weights_only=True)
    assert last["phase_index"] == len(tags)  # the final checkpoint is past the last phase
    return r


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_experiment_smoke_run_writes_all_outputs(experiment, smoke_run):
    run_dir, result = smoke_run(experiment)
    r = check_run(run_dir, experiment)
    assert r["evaluation"] == {k: v for k, v in result["evaluation"].items()}


def test_cli_run_djcc_muling(tmp_path, smoke_run):
    run_dir = tmp_path / "run"
    p = cli("+experiment=djcc_muling", "budget=smoke", "progress=false", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    out = p.stdout
    assert "\x1b[" not in out + p.stderr and "Initialized LazyTensorStorage" not in out  # no TorchRL INFO lines
    assert re.search(r"djcc_muling: N_step median \d+ \(mean [\d.]+\), success [\d.]+%; oracle planner median \d+", out)
    assert f"results:     {run_dir / 'results.json'}" in out
    assert f"figures:     {run_dir / 'figures'}" in out
    assert f"checkpoints: {run_dir / 'checkpoints'}" in out
    assert f"tensorboard --logdir {run_dir / 'tensorboard'}" in out
    assert not (tmp_path / "outputs").exists(), "the CLI wrote outside hydra.run.dir"
    r = check_run(run_dir, "djcc_muling")
    # Same seed, same config: the command line reproduces the in-process run exactly.
    ref_dir, ref = smoke_run("djcc_muling")
    assert r["evaluation"] == ref["evaluation"]
    assert r["oracle_planner"] == ref["oracle_planner"]
    assert_same_weights(policy_weights(run_dir), policy_weights(ref_dir))
