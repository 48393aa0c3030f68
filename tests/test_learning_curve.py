"""The learning curve (budget.curve_n_test): a greedy test after every checkpoint, recorded with
the episodes and the training time so far, that changes nothing the run trains or tests."""

from __future__ import annotations

import pytest
from _pipeline import assert_same_weights, policy_weights, smoke_cfg

from cppomdp_rl.training.run import run_experiment
from cppomdp_rl.training.trainer import Interrupted, Trainer

pytestmark = pytest.mark.e2e

EXPERIMENT = "cjcc_muling"  # robot and sensor phases, two chunks each on smoke


@pytest.fixture(scope="module")
def curve_run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("curve")
    return run_dir, run_experiment(smoke_cfg(EXPERIMENT, "budget.curve_n_test=40"), run_dir)


def test_a_curve_point_follows_every_checkpoint_of_every_phase(curve_run):
    _, r = curve_run
    for phase in r["phases"]:
        curve = phase["curve"]
        episodes = [p["episodes"] for p in curve]
        assert episodes == sorted(episodes) and episodes[-1] == phase["episodes"]
        assert len(episodes) == -(-phase["episodes"] // r["config"]["budget"]["checkpoint_every"])
        for p in curve:
            assert 1 <= p["n_step_p50"] <= r["config"]["env"]["K"] and 0.0 <= p["success_rate"] <= 1.0
            assert 0 < p["phase_wall_s"] <= phase["wall_s"] + 1e-6
    times = [p["train_wall_s"] for phase in r["phases"] for p in phase["curve"]]
    assert times == sorted(times) and times[-1] <= r["train_wall_s"] + 1e-6
    # and in TensorBoard, per phase, as many points as the record holds
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    board = EventAccumulator(str(curve_run[0] / "tensorboard"))
    board.Reload()
    for phase in r["phases"]:
        logged = [e.value for e in board.Scalars(f"{phase['tag']}/greedy_success_rate")]
        assert logged == pytest.approx([p["success_rate"] for p in phase["curve"]])


def test_the_curve_changes_nothing_the_run_trains_or_tests(curve_run, smoke_run):
    run_dir, r = curve_run
    ref_dir, ref = smoke_run(EXPERIMENT)
    assert r["evaluation"] == ref["evaluation"]
    assert [p["episodes"] for p in r["phases"]] == [p["episodes"] for p in ref["phases"]]
    assert all("curve" not in p for p in ref["phases"])
    assert_same_weights(policy_weights(run_dir), policy_weights(ref_dir))


def test_the_last_point_is_the_final_test_on_as_many_episodes(tmp_path):
    """The curve plays the run's own test grids: its last point equals a final test of that size."""
    cfg = smoke_cfg("oc_muling", "budget.curve_n_test=60", "budget.n_test=60", "budget.planner_n_test=10")
    r = run_experiment(cfg, tmp_path / "run")
    last = r["phases"][-1]["curve"][-1]
    assert last["n_step_p50"] == r["evaluation"]["n_step_p50"]
    assert last["success_rate"] == r["evaluation"]["success_rate"]


def test_a_resumed_run_keeps_the_curve_of_the_uninterrupted_one(curve_run, tmp_path, monkeypatch):
    _, ref = curve_run
    original, calls = Trainer.run_chunk, []

    def run_chunk(self, *args, **kwargs):
        out = original(self, *args, **kwargs)
        calls.append(1)
        if len(calls) == 3:  # inside the sensor phase
            self.stop_requested = True
        return out

    monkeypatch.setattr(Trainer, "run_chunk", run_chunk)
    cfg = smoke_cfg(EXPERIMENT, "budget.curve_n_test=40")
    with pytest.raises(Interrupted):
        run_experiment(cfg, tmp_path / "run")
    monkeypatch.setattr(Trainer, "run_chunk", original)
    r = run_experiment(smoke_cfg(EXPERIMENT, f"resume={tmp_path / 'run'}"), tmp_path / "unused")
    strip = lambda phases: [[{k: v for k, v in p.items() if not k.endswith("wall_s")} for p in ph["curve"]]
                            for ph in phases]
    assert strip(r["phases"]) == strip(ref["phases"])
