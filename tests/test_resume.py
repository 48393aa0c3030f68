"""Interrupt and resume: a run stopped after a checkpoint and resumed ends exactly where the
uninterrupted run with the same seed ends (CPU); broken checkpoints fail clearly and harmlessly."""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import signal

import pytest
from _pipeline import (assert_same_weights, cli, files_in, interrupt_when, policy_weights, smoke_cfg,
                       stop_after_first_chunk, tree_digest)

from cppomdp_rl.training import checkpoint
from cppomdp_rl.training.run import run_experiment
from cppomdp_rl.training.trainer import Interrupted, Trainer

pytestmark = pytest.mark.e2e

EXPERIMENT = "cjcc_muling"  # three phases, two learning groups, two chunks per phase on smoke


def results(run_dir) -> dict:
    return json.loads((run_dir / "results.json").read_text())


def tensorboard_scalars(run_dir) -> dict:
    """{tag: [(step, value), ...]} as TensorBoard shows it (purged events dropped)."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    ea = EventAccumulator(str(run_dir / "tensorboard"), size_guidance={"scalars": 0})
    ea.Reload()
    return {t: [(e.step, round(e.value, 5)) for e in ea.Scalars(t)] for t in ea.Tags()["scalars"]}


def assert_same_outcome(run_dir, ref_dir, ref: dict) -> None:
    r = results(run_dir)
    assert r["evaluation"] == ref["evaluation"]
    assert r["oracle_planner"] == ref["oracle_planner"]
    for p, q in zip(r["phases"], ref["phases"], strict=True):
        assert {k: v for k, v in p.items() if k != "wall_s"} == {k: v for k, v in q.items() if k != "wall_s"}
    assert_same_weights(policy_weights(run_dir), policy_weights(ref_dir))


@pytest.mark.parametrize("stop_after_chunk", [1, 3, 4])  # mid robot phase, mid sensor phase, phase boundary
def test_resume_in_process_matches_uninterrupted(stop_after_chunk, tmp_path, monkeypatch, smoke_run):
    ref_dir, ref = smoke_run(EXPERIMENT)
    cfg = smoke_cfg(EXPERIMENT)
    run_dir = tmp_path / "run"
    original = Trainer.run_chunk
    calls = []

    def run_chunk(self, *args, **kwargs):
        out = original(self, *args, **kwargs)
        calls.append(1)
        if len(calls) == stop_after_chunk:
            self.stop_requested = True  # what the SIGINT handler does
        return out

    monkeypatch.setattr(Trainer, "run_chunk", run_chunk)
    with pytest.raises(Interrupted, match="last checkpoint"):
        run_experiment(cfg, run_dir)
    monkeypatch.setattr(Trainer, "run_chunk", original)
    assert not (run_dir / "results.json").exists()
    state = checkpoint.load(run_dir / "checkpoints" / "last.pt")
    done = sum(r["episodes"] for r in state["records"])
    assert 0 < done < sum(r["episodes"] for r in ref["phases"])

    run_experiment(dataclasses.replace(cfg, resume=str(run_dir)), tmp_path / "unused")
    assert files_in(tmp_path / "unused") == []
    assert_same_outcome(run_dir, ref_dir, ref)


def test_a_prioritized_replay_run_resumes_exactly(tmp_path, monkeypatch, smoke_run):
    """TorchRL's PrioritizedSampler draws from numpy's global generator, which no checkpoint holds:
    seeded at every chunk, a run stopped after its first chunk resumes to the uninterrupted results."""
    overrides = ("robot.prioritized=true", "budget.robot_episodes=24")
    ref_dir, ref = smoke_run("cc_muling", *overrides)
    cfg = smoke_cfg("cc_muling", *overrides)
    stop_after_first_chunk(cfg, tmp_path / "run", monkeypatch)
    import numpy as np

    np.random.seed(12345)  # whatever the generator holds now, the resumed chunk reseeds it
    run_experiment(dataclasses.replace(cfg, resume=str(tmp_path / "run")), tmp_path / "unused")
    assert_same_outcome(tmp_path / "run", ref_dir, ref)


@pytest.mark.parametrize("signal_at_batch", [18, 36])  # mid robot phase 1, mid the final robot phase
def test_resume_after_signal_mid_chunk_matches_uninterrupted(signal_at_batch, tmp_path, monkeypatch, smoke_run):
    """A real SIGINT lands inside a chunk, while the collector is running."""
    ref_dir, ref = smoke_run(EXPERIMENT)
    cfg = smoke_cfg(EXPERIMENT)
    run_dir = tmp_path / "run"
    original = Trainer.log_batch
    calls = []

    def log_batch(self, *args, **kwargs):
        original(self, *args, **kwargs)
        calls.append(1)
        if len(calls) == signal_at_batch:
            os.kill(os.getpid(), signal.SIGINT)  # the trainer's handler turns it into stop_requested

    monkeypatch.setattr(Trainer, "log_batch", log_batch)
    before = signal.getsignal(signal.SIGINT)  # SIG_IGN when the test runner was started in the background
    with pytest.raises(Interrupted):
        run_experiment(cfg, run_dir)
    monkeypatch.setattr(Trainer, "log_batch", original)
    assert signal.getsignal(signal.SIGINT) is before  # the trainer restored it
    assert not (run_dir / "results.json").exists()

    run_experiment(dataclasses.replace(cfg, resume=str(run_dir)), tmp_path / "unused")
    assert_same_outcome(run_dir, ref_dir, ref)
    # The dropped partial chunk's scalars were written before the stop: TensorBoard must show the
    # uninterrupted run's curves, not those plus a duplicate stretch.
    got, want = tensorboard_scalars(run_dir), tensorboard_scalars(ref_dir)
    assert got.keys() == want.keys()
    for tag in want:
        assert got[tag] == want[tag], tag


def test_signal_before_the_first_checkpoint_leaves_nothing_to_resume(tmp_path, monkeypatch):
    original = Trainer.log_batch
    calls = []

    def log_batch(self, *args, **kwargs):
        original(self, *args, **kwargs)
        calls.append(1)
        if len(calls) == 2:
            os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(Trainer, "log_batch", log_batch)
    with pytest.raises(Interrupted, match="before the first checkpoint"):
        run_experiment(smoke_cfg("oc_muling"), tmp_path)
    assert not (tmp_path / "checkpoints" / "last.pt").exists()  # no checkpoint of a partial chunk


def test_sigint_then_cli_resume_matches_uninterrupted(tmp_path, smoke_run):
    ref_dir, ref = smoke_run(EXPERIMENT)
    run_dir = tmp_path / "run"
    last = run_dir / "checkpoints" / "last.pt"
    rc, out, err = interrupt_when(last, f"+experiment={EXPERIMENT}", "budget=smoke", "progress=false",
                                  f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert rc == 130, err[-3000:]
    assert "interrupted: stopped by a signal" in err
    assert f"resume with: python -m cppomdp_rl resume={run_dir}" in err
    assert not (run_dir / "results.json").exists() and not (run_dir / "checkpoints" / "policy.pt").exists()

    scratch = tmp_path / "scratch"
    p = cli(f"resume={run_dir}", f"hydra.run.dir={scratch}", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert f"resuming {run_dir} at phase" in p.stdout
    assert f"results:     {run_dir / 'results.json'}" in p.stdout
    assert files_in(scratch) == [], "a resumed run wrote into the new hydra.run.dir"
    assert not scratch.exists(), "a resumed run left Hydra's empty run directory behind"
    assert_same_outcome(run_dir, ref_dir, ref)


def truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def scramble(path):
    path.write_bytes(os.urandom(path.stat().st_size))


@pytest.mark.parametrize("damage", [truncate, scramble], ids=["truncated", "random_bytes"])
def test_broken_checkpoint_fails_clearly_and_touches_nothing(damage, tmp_path, smoke_run):
    ref_dir, _ = smoke_run(EXPERIMENT)
    run_dir = tmp_path / "run"
    shutil.copytree(ref_dir, run_dir)
    last = run_dir / "checkpoints" / "last.pt"
    damage(last)
    before = tree_digest(run_dir)

    cfg = dataclasses.replace(smoke_cfg(EXPERIMENT), resume=str(run_dir))
    with pytest.raises(checkpoint.CheckpointError, match="corrupt or truncated") as e:
        run_experiment(cfg, tmp_path / "unused")
    assert str(last) in str(e.value)
    assert tree_digest(run_dir) == before

    scratch = tmp_path / "scratch"
    p = cli(f"resume={run_dir}", f"hydra.run.dir={scratch}", cwd=tmp_path)
    assert p.returncode == 2, (p.returncode, p.stderr[-3000:])
    assert f"error: checkpoint {last} is corrupt or truncated" in p.stderr
    assert "Traceback" not in p.stderr
    assert tree_digest(run_dir) == before
    assert files_in(scratch) == []
