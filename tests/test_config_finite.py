"""Every float key is finite and in a stated range; a bad seed or a device that is not there is an
error naming the key, before anything is written.

Before: env.drift_power=inf (or 400) made the drift table NaN and the run exited 0, env.rho=inf
paid an infinite reward, env.eta=inf died after a phase as "training diverged", seed=2**64 died in
torch.manual_seed and device=cuda without CUDA gave a traceback and left a config.yaml behind.
"""

from __future__ import annotations

import dataclasses
import re

import pytest
import torch
from _pipeline import cli, compose_cfg, files_in

from cppomdp_rl.config import BudgetConfig, StrategyConfig, TrainConfig
from cppomdp_rl.envs.config import EnvConfig
from cppomdp_rl.envs.grid import DriftSampler
from cppomdp_rl.learners.dqn import DQNConfig

BASE = ("+experiment=djcc_muling", "budget=smoke", "progress=false")
NON_FINITE = ("nan", "inf", "-inf")


def float_keys(cls, prefix: str) -> list[str]:
    return [f"{prefix}.{f.name}" for f in dataclasses.fields(cls) if "float" in str(f.type)]


FLOAT_KEYS = (float_keys(EnvConfig, "env") + float_keys(DQNConfig, "robot") + float_keys(DQNConfig, "sensors")
              + ["strategy.aloha_p"])


def test_the_float_keys_are_all_listed():
    assert {"env.v_l", "env.rho", "env.sigma", "env.eta", "env.drift_power", "robot.lr", "robot.gamma", "robot.tau",
            "robot.eps_init", "robot.eps_end", "robot.eps_fraction", "robot.max_grad_norm",
            "robot.explore_probs", "sensors.lr", "strategy.aloha_p"} <= set(FLOAT_KEYS)
    assert not float_keys(TrainConfig, "") and not float_keys(BudgetConfig, "budget")  # no float keys elsewhere
    assert float_keys(StrategyConfig, "strategy") == ["strategy.aloha_p"]


def override(key: str, value: str) -> str:
    if key.endswith("explore_probs"):  # a list: one bad probability among valid ones
        n = 9 if key.startswith("sensors") else 4  # the range check comes before the length check
        return f"{key}=[{value}" + ",0" * (n - 1) + "]"
    return f"{key}={value}"


@pytest.mark.parametrize("value", NON_FINITE)
@pytest.mark.parametrize("key", FLOAT_KEYS)
def test_a_non_finite_float_is_refused_naming_the_key(key, value):
    with pytest.raises(ValueError, match=rf"^{re.escape(key)}=.* is invalid: must be"):
        compose_cfg(*BASE, override(key, value))


@pytest.mark.parametrize("setting", ["env.drift_power=400", "env.drift_power=100.5", "env.rho=1e7", "env.sigma=2e6",
                                     "env.eta=1e9", "env.v_l=25", "robot.lr=2", "robot.max_grad_norm=1e7"])
def test_a_float_past_its_stated_range_is_refused(setting):
    key = setting.split("=")[0]
    with pytest.raises(ValueError, match=rf"^{re.escape(key)}=.* is invalid: must be .*finite, in"):
        compose_cfg(*BASE, setting)


def test_the_drift_table_is_checked_finite():
    # drift_power within its range, on a grid so large that N**drift_power overflows float64
    with pytest.raises(ValueError, match=r"^env.drift_power=100.0 is invalid: the drift table is not finite for N=1503"):
        EnvConfig(N=1503, drift_power=100.0).validate()
    with pytest.raises(ValueError, match="env.drift_power"):
        DriftSampler(1503, 100.0, torch.device("cpu"))
    assert torch.isfinite(DriftSampler(12, 100.0, torch.device("cpu")).cdf).all()


@pytest.mark.parametrize("seed", [2**64, 2**63, -1])
def test_a_seed_out_of_range_is_refused(seed):
    with pytest.raises(ValueError, match=rf"^seed={seed} is invalid: must be an integer in \[0, 2\*\*63-1\]"):
        compose_cfg(*BASE, f"seed={seed}")


def test_the_largest_seed_is_accepted():
    assert compose_cfg(*BASE, f"seed={2**63 - 1}").seed == 2**63 - 1


@pytest.mark.parametrize("device", ["cuda", "cuda:0", "cuda:7"])
def test_a_cuda_device_the_machine_lacks_is_refused(device, monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    with pytest.raises(ValueError, match=rf"^device='{device}' is invalid: this machine has 0 CUDA device"):
        compose_cfg(*BASE, f"device={device}")


CUDA = torch.cuda.is_available()


@pytest.mark.e2e
@pytest.mark.parametrize("setting", ["env.drift_power=inf", "env.rho=inf", "env.eta=inf", f"seed={2**64}",
                                     pytest.param("device=cuda", marks=pytest.mark.skipif(CUDA, reason="has CUDA"))])
def test_the_cli_refuses_before_writing_anything(setting, tmp_path):
    key = setting.split("=")[0]
    run_dir = tmp_path / "run"
    p = cli(*BASE, setting, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    assert f"error: {key}=" in p.stderr and "is invalid" in p.stderr, p.stderr[-2000:]
    assert "Traceback" not in p.stderr
    assert not run_dir.exists() and files_in(tmp_path) == []


@pytest.mark.e2e
@pytest.mark.skipif(CUDA, reason="this machine has CUDA")
def test_evaluate_refuses_a_missing_cuda_device(tmp_path):
    out = tmp_path / "eval.json"
    p = cli("device=cuda", "n_test=4", f"out={out}", cwd=tmp_path, module="cppomdp_rl.cli.evaluate")
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    assert "error: device='cuda' is invalid" in p.stderr and "Traceback" not in p.stderr, p.stderr[-2000:]
    assert files_in(tmp_path) == []
