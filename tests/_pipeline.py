"""Shared helpers for the training-pipeline tests (config composition, CLI runs, run outputs)."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

from cppomdp_rl.config import STRATEGIES as _STRATEGIES
from cppomdp_rl.envs.scenarios import SCENARIOS as _SCENARIOS

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
PYTHON = sys.executable  # the virtualenv's interpreter that runs pytest
STRATEGIES = tuple(_STRATEGIES)  # the registries' names, in their order
SCENARIOS = tuple(_SCENARIOS)
EXPERIMENTS = tuple(f"{s}_{t}" for s in STRATEGIES for t in SCENARIOS)
JCC = tuple(s for s in STRATEGIES if _STRATEGIES[s].learn_sensors)
SMOKE = ("budget=smoke", "progress=false")

EVAL_KEYS = ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95", "success_rate",
             "transmissions_per_comm_slot", "collisions_per_comm_slot")
RUN_OUTPUTS = ("config.yaml", "results.json", "n_step_test.npy", "figures/n_step_boxplot.png",
               "figures/heatmaps.png", "figures/training_curve.png", "checkpoints/last.pt", "checkpoints/policy.pt")


def compose_cfg(*overrides: str):
    """The validated `TrainConfig` that `python -m cppomdp_rl <overrides>` would run."""
    from hydra import compose, initialize_config_dir

    from cppomdp_rl.studies.config import register_configs, to_dataclass

    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return to_dataclass(compose("config", overrides=list(overrides)))


def smoke_cfg(experiment: str, *overrides: str):
    return compose_cfg(f"+experiment={experiment}", *SMOKE, *overrides)


def cli_env() -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", PYTHONUNBUFFERED="1")
    env.pop("HYDRA_FULL_ERROR", None)
    return env


def cli(*args: str, cwd: Path, module: str = "cppomdp_rl", timeout: float = 300) -> subprocess.CompletedProcess:
    """Run `python -m <module> <args>` the way a user does; cwd is a scratch directory."""
    return subprocess.run([PYTHON, "-m", module, *args], cwd=cwd, env=cli_env(), capture_output=True, text=True,
                          timeout=timeout)


def interrupt_when(path: Path, *args: str, cwd: Path, delay: float = 0.0, timeout: float = 300):
    """Run `python -m cppomdp_rl <args>`, send it SIGINT `delay` s after `path` appears; (rc, stdout, stderr)."""
    import signal
    import time

    def default_sigint():
        signal.signal(signal.SIGINT, signal.SIG_DFL)  # a background test runner may hand SIG_IGN down

    proc = subprocess.Popen([PYTHON, "-m", "cppomdp_rl", *args], cwd=cwd, env=cli_env(), text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=default_sigint)
    try:
        deadline = time.monotonic() + timeout
        while not path.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert path.exists(), f"{path} did not appear"
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, out, err


def tree_digest(root: Path) -> dict[str, str]:
    """relative path → sha256 of every file below `root` (to check that nothing was touched)."""
    root = Path(root)
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def files_in(root: Path) -> list[str]:
    root = Path(root)
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()) if root.exists() else []


def policy_weights(run_dir: Path) -> dict:
    from cppomdp_rl.training import checkpoint

    return checkpoint.load(Path(run_dir) / "checkpoints" / "policy.pt")


def assert_same_weights(a: dict, b: dict) -> None:
    import torch

    assert a.keys() == b.keys()
    for group in a:
        if group == "format":
            continue
        assert a[group].keys() == b[group].keys(), group
        for k in a[group]:
            assert torch.equal(a[group][k], b[group][k]), f"{group}.{k} differs"


def stop_after_first_chunk(cfg, run_dir: Path, monkeypatch) -> None:
    """Runs `cfg` in `run_dir` and stops it, as a SIGINT would, after its first chunk's checkpoint."""
    import pytest

    from cppomdp_rl.training.run import run_experiment
    from cppomdp_rl.training.trainer import Interrupted, Trainer

    original = Trainer.run_chunk

    def run_chunk(self, *args, **kwargs):
        out = original(self, *args, **kwargs)
        self.stop_requested = True
        return out

    monkeypatch.setattr(Trainer, "run_chunk", run_chunk)
    with pytest.raises(Interrupted, match="last checkpoint"):
        run_experiment(cfg, run_dir)
    monkeypatch.setattr(Trainer, "run_chunk", original)
