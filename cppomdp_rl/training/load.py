"""A finished run, loaded to act: its config and greedy policies, without a Trainer (no optimizer,
replay buffer or global seeding): what the evaluate and render commands play."""

from __future__ import annotations

from pathlib import Path

import torch

from ..config import strategy_of
from ..learners import greedy_policy
from . import checkpoint
from .rounds import phases_of
from .run import load_run_config


def load_run(run_dir: Path, device: str = "cpu"):
    """(TrainConfig, robot greedy policy, sender factory) of a finished run: its greedy networks
    and saved weights only, without a Trainer (no optimizer, replay buffer or global seeding)."""
    cfg = load_run_config(run_dir, key="run_dir")
    cfg.device = device
    policy = Path(run_dir) / "checkpoints" / "policy.pt"
    if not policy.is_file() and (Path(run_dir) / "results.json").is_file():
        raise checkpoint.CheckpointError(
            f"{run_dir} holds a finished run's results but not its policies ({policy}): a run kept without "
            "weights; its training folder (<study.runs_dir>/<study>/<run>) has them, or train it again "
            "(docs/results_policy.md)")
    state = checkpoint.load(policy, allow_unchecked=True)  # committed runs predate checksums
    groups = ("robot", "sensors") if cfg.strategy.learn_sensors else ("robot",)
    with torch.random.fork_rng(devices=[]):  # initialising the networks leaves the caller's generator as it was
        policies = {g: greedy_policy(g, getattr(cfg, g), cfg.env, device, cfg.precision) for g in groups}
    for g, policy in policies.items():
        policy.load_state_dict(state[g])
    last = phases_of(cfg)[-1]
    strategy = strategy_of(cfg)
    return cfg, policies["robot"], lambda seed: strategy.sender_for(last, policies, cfg, seed)


__all__ = ["load_run"]
