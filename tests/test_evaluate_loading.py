"""Evaluating a finished run loads its greedy policies only: no Trainer, optimizer, replay buffer or
global seeding; and the evaluate CLI takes the same `threads` key as training."""

from pathlib import Path

import pytest
import torch
import torchrl.data

from cppomdp_rl.cli import evaluate
from cppomdp_rl.training.load import load_run

RUNS = Path(__file__).resolve().parents[1] / "experiments" / "results" / "reproduce"


def refuse(*args, **kwargs):
    raise AssertionError("evaluation allocated an optimizer or a replay buffer")


@pytest.mark.parametrize("run", ["cjcc_debris_s0", "cc_muling_s0"])
def test_evaluating_a_run_allocates_no_optimizer_and_no_buffer(run, monkeypatch):
    monkeypatch.setattr(torch.optim.Adam, "__init__", refuse)
    monkeypatch.setattr(torchrl.data.TensorDictReplayBuffer, "__init__", refuse)
    monkeypatch.setattr(torchrl.data.LazyTensorStorage, "__init__", refuse)
    rng = torch.get_rng_state()
    res = evaluate.run(evaluate.EvaluateConfig(run_dir=str(RUNS / run), n_test=20, num_envs=20, seed=3, threads=1))
    assert torch.equal(torch.get_rng_state(), rng), "loading a run moved torch's global generator"
    assert res["episodes"] >= 20 and 1 <= res["n_step_p50"] <= 100


def test_the_loaded_sender_is_the_runs_learned_sensor():
    cfg, robot, sender_for = load_run(RUNS / "cjcc_debris_s0")
    sender = sender_for(0)
    saved = torch.load(RUNS / "cjcc_debris_s0" / "checkpoints" / "policy.pt", weights_only=True)
    loaded = sender.sender.state_dict()
    assert set(loaded) == set(saved["sensors"]) and all(torch.equal(loaded[k], saved["sensors"][k]) for k in loaded)


def test_threads_is_validated():
    with pytest.raises(ValueError, match="threads=-1 is invalid"):
        evaluate.run(evaluate.EvaluateConfig(robot="random", threads=-1))
