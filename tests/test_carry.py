"""Carrying a stopped run without its replay buffers (cppomdp_rl/training/carry.py): packed at a
phase boundary it resumes exactly; packed inside a phase it resumes, and says it did not; a study
continues a packed run and drops the packed copy once the run is kept."""

from __future__ import annotations

import dataclasses
import json

import pytest
from _pipeline import compose_cfg, smoke_cfg
from test_resume import EXPERIMENT, assert_same_outcome, results

from cppomdp_rl.studies.training_study import collect, pack_stopped, plan
from cppomdp_rl.training import carry, checkpoint
from cppomdp_rl.training.run import run_experiment
from cppomdp_rl.training.trainer import Interrupted, Trainer

pytestmark = pytest.mark.e2e


def stopped_run(run_dir, stop_after_chunk: int, monkeypatch):
    """A smoke run of EXPERIMENT stopped (as by SIGINT) after its `stop_after_chunk`-th chunk."""
    original, calls = Trainer.run_chunk, []

    def run_chunk(self, *args, **kwargs):
        out = original(self, *args, **kwargs)
        calls.append(1)
        if len(calls) == stop_after_chunk:
            self.stop_requested = True
        return out

    monkeypatch.setattr(Trainer, "run_chunk", run_chunk)
    with pytest.raises(Interrupted):
        run_experiment(smoke_cfg(EXPERIMENT), run_dir)
    monkeypatch.setattr(Trainer, "run_chunk", original)


def resume(run_dir, tmp_path):
    run_experiment(dataclasses.replace(smoke_cfg(EXPERIMENT), resume=str(run_dir)), tmp_path / "unused")


def test_packed_at_a_phase_boundary_resumes_exactly(tmp_path, monkeypatch, smoke_run):
    ref_dir, ref = smoke_run(EXPERIMENT)
    stopped_run(tmp_path / "run", 4, monkeypatch)  # robot phase and sensor phase done (two chunks each)
    full = (tmp_path / "run" / carry.LAST).stat().st_size
    at = carry.pack(tmp_path / "run", tmp_path / "packed")
    assert at == {"phase": "r1_sensors", "phase_episodes": at["phase_episodes"], "episodes": at["episodes"],
                  "exact": True, "buffers_lost": []} and at["phase_episodes"] > 0
    state = checkpoint.load(tmp_path / "packed" / carry.LAST)
    assert all("buffer" not in s for s in state["learners"].values())
    assert (tmp_path / "packed" / carry.LAST).stat().st_size < full / 2
    carry.unpack(tmp_path / "packed", tmp_path / "elsewhere")
    resume(tmp_path / "elsewhere", tmp_path)
    assert_same_outcome(tmp_path / "elsewhere", ref_dir, ref)
    assert results(tmp_path / "elsewhere")["carried"] == [at]


def test_packed_inside_a_phase_resumes_and_records_what_it_lost(tmp_path, monkeypatch, capsys):
    stopped_run(tmp_path / "run", 1, monkeypatch)  # half of robot phase 1
    at = carry.pack(tmp_path / "run", tmp_path / "packed")
    assert at["phase"] == "r1_robot" and not at["exact"] and at["buffers_lost"] == ["robot"]
    carry.unpack(tmp_path / "packed", tmp_path / "elsewhere")
    resume(tmp_path / "elsewhere", tmp_path)
    assert "replay buffers of robot" in capsys.readouterr().out
    assert results(tmp_path / "elsewhere")["carried"] == [at]


def test_packed_exactly_from_inside_a_phase_resumes_from_its_start(tmp_path, monkeypatch, smoke_run):
    ref_dir, ref = smoke_run(EXPERIMENT)
    stopped_run(tmp_path / "run", 1, monkeypatch)  # inside the first phase: no boundary to carry yet
    assert carry.pack(tmp_path / "run", tmp_path / "packed", exact=True) is None
    assert not (tmp_path / "packed").exists()
    stopped_run(tmp_path / "run3", 3, monkeypatch)  # the robot phase (two chunks) and one sensor chunk
    assert checkpoint.load(tmp_path / "run3" / carry.LAST)["phase_episodes"] > 0
    at = carry.pack(tmp_path / "run3", tmp_path / "packed", exact=True)
    assert at == {"phase": "r1_sensors", "phase_episodes": 0, "episodes": at["episodes"], "exact": True,
                  "buffers_lost": []} and at["episodes"] > 0
    assert carry.pack(tmp_path / "run3", tmp_path / "inexact")["buffers_lost"] == ["sensors"]
    carry.unpack(tmp_path / "packed", tmp_path / "elsewhere")
    resume(tmp_path / "elsewhere", tmp_path)
    assert_same_outcome(tmp_path / "elsewhere", ref_dir, ref)
    assert results(tmp_path / "elsewhere")["carried"] == [at]


def test_a_group_that_keeps_its_buffer_across_phases_is_not_exact_at_a_boundary():
    cfg = smoke_cfg(EXPERIMENT, "robot.clear_buffer_each_phase=false")
    state = {"phase_index": 1, "phase_episodes": 0, "learners": {"robot": {}, "sensors": {}}}
    assert carry.dropped_transitions(state, cfg) == ["robot"]
    assert carry.dropped_transitions(state, smoke_cfg(EXPERIMENT)) == []


def test_unpack_never_replaces_a_checkpoint(tmp_path):
    checkpoint.save(tmp_path / "packed" / carry.LAST, {"format": 2})
    (tmp_path / "packed" / "config.yaml").write_text("seed: 0\n")
    checkpoint.save(tmp_path / "run" / carry.LAST, {"format": 2, "mine": True})
    with pytest.raises(ValueError, match="already holds a checkpoint"):
        carry.unpack(tmp_path / "packed", tmp_path / "run")
    assert checkpoint.load(tmp_path / "run" / carry.LAST)["mine"]


def test_a_study_continues_a_packed_run_and_drops_it_once_kept(tmp_path, monkeypatch):
    cfg = compose_cfg("+study=kp_eta", "budget=smoke", "+study/kp_eta=cjcc", "env.K_p=2",
                      f"study.runs_dir={tmp_path / 'runs'}", f"study.results_dir={tmp_path / 'kept'}",
                      f"study.stopped_dir={tmp_path / 'stopped'}", "progress=false")
    name, run = cfg.study.name, cfg.study.run
    first = tmp_path / "first" / name / run  # the machine it stopped on
    original, calls = Trainer.run_chunk, []

    def run_chunk(self, *args, **kwargs):
        out = original(self, *args, **kwargs)
        calls.append(1)
        self.stop_requested = len(calls) == 2
        return out

    monkeypatch.setattr(Trainer, "run_chunk", run_chunk)
    with pytest.raises(Interrupted):
        run_experiment(cfg, first)
    monkeypatch.setattr(Trainer, "run_chunk", original)
    [(packed_run, at)] = pack_stopped(name, tmp_path / "first", tmp_path / "stopped")
    assert packed_run == run and at["episodes"] > 0

    wrong = dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, eta=2.0))
    with pytest.raises(ValueError, match=r"holds a stopped run with env.eta=0.0 \(the study: 2.0\)"):
        plan(wrong, tmp_path / "runs" / name / run)
    assert not (tmp_path / "runs" / name / run / carry.LAST).exists()

    assert plan(cfg, tmp_path / "runs" / name / run) == ("resume", tmp_path / "runs" / name / run)
    run_experiment(dataclasses.replace(cfg, resume=str(tmp_path / "runs" / name / run)), tmp_path / "unused")
    assert collect(name, tmp_path / "runs", tmp_path / "kept", None, stopped_root=tmp_path / "stopped") == [run]
    kept = json.loads((tmp_path / "kept" / name / run / "results.json").read_text())
    assert kept["carried"] == [at] and not (tmp_path / "stopped" / name / run).exists()
