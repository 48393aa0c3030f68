"""resume= continues only the run that wrote the checkpoint, with that run's config: a checkpoint of
another run, an edited config.yaml or an override on the command line (other than threads and
progress) is refused naming what differs, and nothing is touched.

Before: a CJCC last.pt copied into a CC run folder "resumed at phase 4/1" and overwrote the CC
run's results; `resume=<dir> seed=9 budget.n_test=64 env.K=50` exited 0 with the saved values; and
after a resume train_wall_s counted only the resumed part.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import time

import pytest
import torch
from _pipeline import cli, files_in, smoke_cfg, tree_digest

from cppomdp_rl.training import checkpoint
from cppomdp_rl.training.run import check_resume_overrides, run_experiment
from cppomdp_rl.training.trainer import Interrupted, Trainer, run_identity

pytestmark = pytest.mark.e2e


def copy_run(src, dst):
    shutil.copytree(src, dst)
    return dst, tree_digest(dst)


def resume(run_dir, **kw):
    return run_experiment(dataclasses.replace(smoke_cfg("cc_muling"), resume=str(run_dir), **kw), run_dir.parent / "x")


def test_a_checkpoint_of_another_run_is_refused(tmp_path, smoke_run):
    cc_dir, _ = smoke_run("cc_muling")
    cjcc_dir, _ = smoke_run("cjcc_muling")
    run_dir, _ = copy_run(cc_dir, tmp_path / "run")
    shutil.copy2(cjcc_dir / "checkpoints" / "last.pt", run_dir / "checkpoints" / "last.pt")
    before = tree_digest(run_dir)
    with pytest.raises(checkpoint.CheckpointError, match="belongs to another run: experiment 'cjcc_muling' "
                                                         r"\(this run: 'cc_muling'\), strategy 'cjcc'") as e:
        resume(run_dir)
    assert str(run_dir / "checkpoints" / "last.pt") in str(e.value)
    assert tree_digest(run_dir) == before


def test_an_edited_config_is_refused(tmp_path, smoke_run):
    run_dir, _ = copy_run(smoke_run("cc_muling")[0], tmp_path / "run")
    cfg = run_dir / "config.yaml"
    cfg.write_text(cfg.read_text().replace("seed: 0", "seed: 9"))
    before = tree_digest(run_dir)
    with pytest.raises(checkpoint.CheckpointError, match="belongs to another run: config_sha256"):
        resume(run_dir)
    assert tree_digest(run_dir) == before


def test_the_identity_leaves_out_only_what_cannot_change_the_trajectory():
    cfg = smoke_cfg("cc_muling")
    same = [dataclasses.replace(cfg, threads=3, progress=False, figures=False, env_backend="torch"),
            dataclasses.replace(cfg, budget=dataclasses.replace(cfg.budget, n_test=64, eval_envs=3))]
    assert all(run_identity(c) == run_identity(cfg) for c in same)
    other = [dataclasses.replace(cfg, seed=1), dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, K=50)),
             dataclasses.replace(cfg, budget=dataclasses.replace(cfg.budget, checkpoint_every=4)),
             dataclasses.replace(cfg, robot=dataclasses.replace(cfg.robot, lr=0.5))]
    assert all(run_identity(c)["config_sha256"] != run_identity(cfg)["config_sha256"] for c in other)


@pytest.mark.parametrize("override", ["seed=9", "budget.n_test=64", "env.K=50", "+experiment=cjcc_muling"])
def test_an_override_with_resume_is_refused_naming_it(override, tmp_path, smoke_run):
    run_dir, before = copy_run(smoke_run("cc_muling")[0], tmp_path / "run")
    p = cli(f"resume={run_dir}", "progress=false", override, cwd=tmp_path)
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    assert f"error: {override} is invalid with resume=" in p.stderr and "threads and progress and keep_freed_memory" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr
    assert tree_digest(run_dir) == before
    assert list(tmp_path.iterdir()) == [run_dir]


def test_threads_and_progress_are_the_allowed_overrides():
    check_resume_overrides(["resume=/x", "threads=2", "progress=false"])
    for bad in ("seed=1", "+experiment=oc_muling", "~figures", "++env.K=3", "budget=paper"):
        with pytest.raises(ValueError, match=rf"^{bad.replace('+', '[+]')} is invalid with resume="):
            check_resume_overrides(["resume=/x", bad])


def test_a_checkpoint_from_before_identities_is_refused_clearly(tmp_path, smoke_run):
    run_dir, _ = copy_run(smoke_run("cc_muling")[0], tmp_path / "run")
    last = run_dir / "checkpoints" / "last.pt"
    state = checkpoint.load(last)
    old = {k: v for k, v in state.items() if k not in ("identity", "train_wall_s")} | {"format": 1}
    torch.save(old, last)  # as the earlier version wrote it: no checksum either
    with pytest.raises(checkpoint.CheckpointError, match="has no checksum"):
        resume(run_dir)
    checkpoint.save(last, old)
    with pytest.raises(checkpoint.CheckpointError, match="has format 1, expected 2: .* older version"):
        resume(run_dir)


def test_train_wall_s_counts_the_time_before_the_interruption(tmp_path, monkeypatch):
    cfg = smoke_cfg("cc_muling")
    run_dir = tmp_path / "run"
    original = Trainer.run_chunk

    def slow_first_chunk(self, *args, **kwargs):
        time.sleep(4)  # training time of the invocation that is interrupted
        out = original(self, *args, **kwargs)
        self.stop_requested = True  # what the SIGINT handler does: stop at this chunk's checkpoint
        return out

    monkeypatch.setattr(Trainer, "run_chunk", slow_first_chunk)
    with pytest.raises(Interrupted, match="last checkpoint"):
        run_experiment(cfg, run_dir)
    monkeypatch.setattr(Trainer, "run_chunk", original)
    r = run_experiment(dataclasses.replace(cfg, resume=str(run_dir)), tmp_path / "unused")
    # The phases' wall_s are the chunks' times, the interrupted chunk's 4 s included: the total
    # training time is at least their sum, not the resumed invocation's time alone.
    assert r["train_wall_s"] >= sum(p["wall_s"] for p in r["phases"]) >= 4


def test_a_resume_removes_the_temp_files_of_a_killed_writer(tmp_path, smoke_run):
    run_dir, _ = copy_run(smoke_run("cc_muling")[0], tmp_path / "run")
    for name in ("checkpoints/.last.pt.k9x2abcd.tmp", "checkpoints/.policy.pt.p0q1.tmp", ".results.json.zz.tmp"):
        (run_dir / name).write_bytes(b"")  # what kill -9 during a write leaves
    resume(run_dir)
    assert not [f for f in files_in(run_dir) if f.endswith(".tmp")]
    assert json.loads((run_dir / "results.json").read_text())["experiment"] == "cc_muling"
