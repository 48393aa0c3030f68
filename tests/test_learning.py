"""Learning is real: on a small data-muling grid with the oracle channel, the OC robot trained for
a short budget reaches the vessel much faster than a random robot (about 25 s on a 2-core CPU;
learned median N_step 14-27 against the random robot's 100 over seeds 0-4 when it was tuned)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _pipeline import compose_cfg

from cppomdp_rl.planners import RandomRobot
from cppomdp_rl.training import checkpoint
from cppomdp_rl.training.evaluation import evaluate
from cppomdp_rl.training.run import run_experiment

pytestmark = pytest.mark.slow

OVERRIDES = (
    "+experiment=oc_muling", "progress=false", "figures=false", "seed=0",
    "env.N=6", "env.n_targets=1",
    "budget.robot_episodes=2500", "budget.num_envs=32", "budget.frames_per_env=16", "budget.checkpoint_every=2500",
    "budget.n_test=200", "budget.eval_envs=50",
    "robot.lr=1e-3", "robot.batch_size=64", "robot.updates_per_batch=8", "robot.warmup=500",
    "robot.buffer_size=20000", "robot.eps_end=0.05", "robot.eps_fraction=0.7",
)


def test_oc_robot_beats_random_robot(tmp_path):
    cfg = compose_cfg(*OVERRIDES)
    assert cfg.env.channel == "oracle" and cfg.env.N == 6
    result = run_experiment(cfg, tmp_path)
    learned = result["evaluation"]

    # The random robot on the same test grids (run_experiment's evaluation seed) with the same sender.
    from cppomdp_rl.training.trainer import Trainer

    eval_seed = (cfg.seed + 1_000_003) % (2**31)
    sender = Trainer(cfg, tmp_path / "unused").final_sender(eval_seed)
    rnd = evaluate(cfg.env, RandomRobot(seed=1), sender, cfg.budget.n_test, cfg.budget.eval_envs, eval_seed)

    summary = {"learned": {k: learned[k] for k in ("n_step_p50", "n_step_mean", "success_rate")},
               "random": {k: rnd[k] for k in ("n_step_p50", "n_step_mean", "success_rate")},
               "oracle_planner_p50": result["oracle_planner"]["n_step_p50"], "train_wall_s": result["train_wall_s"]}
    print(json.dumps(summary))
    assert rnd["n_step_p50"] >= 50, f"the random robot is too good for this test to mean anything: {summary}"
    assert learned["n_step_p50"] <= 0.6 * rnd["n_step_p50"], summary
    assert learned["n_step_mean"] < rnd["n_step_mean"], summary
    assert learned["success_rate"] > rnd["success_rate"] + 0.2, summary

    # The training curve improves too: the last training episodes are shorter than the first ones.
    curve = checkpoint.load(tmp_path / "checkpoints" / "last.pt")["curves"]["0"].numpy()
    assert curve.size == result["phases"][0]["episodes"]
    assert np.median(curve[-300:]) <= 0.6 * np.median(curve[:300]), (np.median(curve[:300]), np.median(curve[-300:]))
