"""A checkpoint carries a SHA-256 of everything in it, verified on load: a flipped byte in a
tensor is a CheckpointError naming the file, for evaluation and for resume alike. Checkpoints hold
no uninitialised memory, so identical runs write identical replay buffers.

Before: 64 garbled bytes in policy.pt gave weights up to 1e24 and evaluate exited 0, and last.pt
stored the replay buffer's uninitialised tail.
"""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pytest
import torch
from _pipeline import cli, smoke_cfg, tree_digest
from tensordict import TensorDict

from cppomdp_rl.training.load import load_run
from cppomdp_rl.training import checkpoint
from cppomdp_rl.training.run import run_experiment
from cppomdp_rl.training.trainer import Trainer

COMMITTED = Path(__file__).resolve().parents[1] / "experiments" / "results" / "reproduce" / "cjcc_debris_s0"


def tensor_offset(path: Path, tensor: torch.Tensor) -> int:
    """Where the bytes of `tensor` (one saved in the file) start in the file."""
    raw = tensor.contiguous().view(-1).view(torch.uint8).numpy().tobytes()
    offset = path.read_bytes().find(raw[:256])
    assert offset > 0
    return offset


def garble(path: Path, offset: int, n: int) -> None:
    data = bytearray(path.read_bytes())
    for i in range(offset, offset + n):
        data[i] ^= 0x5A
    path.write_bytes(bytes(data))


def biggest_weight(state: dict) -> torch.Tensor:
    """The largest tensor stored in plain order (conv weights are channels-last in memory)."""
    return max((t for g in ("robot", "sensors") if g in state for t in state[g].values() if t.is_contiguous()),
               key=torch.numel)


@pytest.mark.e2e
@pytest.mark.parametrize("n_bytes", [1, 64])
def test_a_garbled_tensor_in_policy_pt_is_detected(n_bytes, tmp_path, smoke_run):
    run_dir = tmp_path / "run"
    shutil.copytree(smoke_run("cjcc_muling")[0], run_dir)
    policy = run_dir / "checkpoints" / "policy.pt"
    garble(policy, tensor_offset(policy, biggest_weight(checkpoint.load(policy))) + 100, n_bytes)
    torch.load(policy, weights_only=True)  # torch itself loads it without a word
    with pytest.raises(checkpoint.CheckpointError, match=f"checkpoint {policy} is corrupt: its contents do not match"):
        checkpoint.load(policy)
    with pytest.raises(checkpoint.CheckpointError, match="is corrupt"):
        load_run(run_dir)  # a checksum that is there is verified, even where an unchecked file is accepted
    before = tree_digest(run_dir)
    p = cli(f"run_dir={run_dir}", "n_test=4", cwd=tmp_path, module="cppomdp_rl.cli.evaluate")
    assert p.returncode == 2 and f"error: checkpoint {policy} is corrupt" in p.stderr, p.stderr[-2000:]
    assert "Traceback" not in p.stderr and tree_digest(run_dir) == before


@pytest.mark.e2e
def test_a_garbled_tensor_in_last_pt_stops_the_resume(tmp_path, smoke_run):
    run_dir = tmp_path / "run"
    shutil.copytree(smoke_run("cjcc_muling")[0], run_dir)
    last = run_dir / "checkpoints" / "last.pt"
    weights = checkpoint.load(last)["learners"]["robot"]["loss"]
    garble(last, tensor_offset(last, biggest_weight({"robot": weights})) + 8, 1)
    before = tree_digest(run_dir)
    with pytest.raises(checkpoint.CheckpointError, match=f"checkpoint {last} is corrupt"):
        run_experiment(dataclasses.replace(smoke_cfg("cjcc_muling"), resume=str(run_dir)), tmp_path / "unused")
    assert tree_digest(run_dir) == before


@pytest.mark.results
def test_a_checkpoint_without_checksum_is_accepted_only_where_allowed(tmp_path):
    committed = COMMITTED / "checkpoints" / "policy.pt"  # written before checksums
    assert checkpoint.CHECKSUM not in torch.load(committed, weights_only=True)
    with pytest.raises(checkpoint.CheckpointError, match="has no checksum"):
        checkpoint.load(committed)
    assert checkpoint.load(committed, allow_unchecked=True).keys() >= {"robot", "sensors"}
    load_run(COMMITTED)  # evaluating a committed run still works


def test_the_checksum_covers_values_as_well_as_tensors(tmp_path):
    path = tmp_path / "c.pt"
    state = {"format": 1, "eps": 0.25, "rows": [1, 2], "w": torch.arange(6.0).view(2, 3)}
    checkpoint.save(path, state)
    saved = torch.load(path, weights_only=True)
    for key, value in (("eps", 0.5), ("rows", [1, 3]), ("w", torch.zeros(2, 3))):
        torch.save({**saved, key: value}, path)
        with pytest.raises(checkpoint.CheckpointError, match="is corrupt"):
            checkpoint.load(path)
    torch.save(saved, path)
    got = checkpoint.load(path)
    assert got.keys() == state.keys() and torch.equal(got["w"], state["w"]) and got["eps"] == 0.25


@pytest.mark.e2e
def test_a_checkpoint_holds_no_uninitialised_replay_rows():
    trainer = Trainer(smoke_cfg("cc_muling"), Path("/nonexistent"))  # nothing is written: state() only
    buffer = trainer.learners["robot"].buffer
    n = 5
    buffer.extend(TensorDict({"x": torch.ones(n, 3), "y": torch.ones(n, dtype=torch.uint8)}, batch_size=[n]))
    storage = buffer.storage._storage
    storage[n:].apply_(lambda t: t.fill_(7))  # what torch.empty may hand out: yesterday's memory
    saved = trainer.state()["learners"]["robot"]["buffer"]["_storage"]["_storage"]
    for key in ("x", "y"):
        assert (saved[key][:n] == 1).all() and (saved[key][n:] == 0).all(), key
    assert len(buffer) == n
