"""`python -m cppomdp_rl.bench.training --budget <name>`: one row per phase type with the budget's
own learner settings, and a projection of each strategy's whole run from those rows."""

import json
from pathlib import Path

import pytest

from cppomdp_rl.bench.training import budget_config, main
from cppomdp_rl.config.strategies import PAPER_STRATEGIES
from cppomdp_rl.training.rounds import schedule


@pytest.mark.slow
def test_budget_bench_rows_and_projection(tmp_path):
    out = tmp_path / "bench.json"
    main(["--budget", "smoke", "--batches", "2", "--ceiling-every", "1", "--out", str(out)])
    r = json.loads(out.read_text())
    rows = {row["phase_type"]: row for row in r["rows"]}
    assert set(rows) == {"robot phase", "CJCC sensor phase", "DJCC sensor phase"}
    assert rows["DJCC sensor phase"]["channel"] == "distributed" and rows["CJCC sensor phase"]["channel"] == "centralized"
    smoke = budget_config("smoke", "cjcc", "muling", "fp32")
    for row in rows.values():  # the budget's settings, not the bench's laptop defaults
        assert row["updates_per_batch"] == 1 and row["batch_size"] == smoke.robot.batch_size
        assert row["robot_slots_per_s"] > 0 and 0 < row["fraction_of_ceiling"]
    K, b = smoke.env.K, smoke.budget
    per_episode = {"robot": K / rows["robot phase"]["robot_slots_per_s"],
                   "sensors": K / rows["CJCC sensor phase"]["robot_slots_per_s"]}
    expected = sum(p.episodes * per_episode[p.group] for p in schedule(True, b.n_rounds, b.robot_episodes,
                                                                        b.sensor_episodes)) / 60
    assert abs(r["projected_run_minutes"]["cjcc"]["minutes"] - expected) < 1e-9 * max(1, expected)
    assert r["projected_run_minutes"]["oc"]["episodes"] == b.robot_episodes


def test_sensor_learner_bench_runs_each_variant_on_the_same_batches(tmp_path):
    from cppomdp_rl.bench.sensor_learners import VARIANTS
    from cppomdp_rl.bench.sensor_learners import main as sensor_main

    out = tmp_path / "sensor.json"
    sensor_main(["--budget", "smoke", "--batches", "1", "--out", str(out)])
    rows = {row["variant"]: row for row in json.loads(out.read_text())["rows"]}
    assert set(rows) == set(VARIANTS)
    frames = {row["decisions_per_s"] * row["seconds"] for row in rows.values()}
    assert len({round(f) for f in frames}) == 1 and all(row["ms_per_sensor_episode"] > 0 for row in rows.values())


@pytest.mark.results
def test_committed_paper_bench_is_the_paper_budget_and_matches_docs():
    """experiments/bench/training_paper.json (docs/performance.md's Table II rows) was written by
    `--budget paper` with the budget's own learner settings, and performance.md quotes its rows."""
    root = Path(__file__).resolve().parents[1]
    r = json.loads((root / "experiments/bench/training_paper.json").read_text())
    paper = budget_config("paper", "cjcc", "muling", "fp32")
    assert r["budget"] == "paper" and r["machine"] and set(r["projected_run_minutes"]) == set(PAPER_STRATEGIES)
    doc = (root / "docs/performance.md").read_text()
    for row in r["rows"]:
        upb = paper.robot.updates_per_batch if row["group"] == "robot" else paper.sensors.updates_per_batch
        assert row["updates_per_batch"] == upb and row["num_envs"] == paper.budget.num_envs
        assert f"| {row['robot_slots_per_s']:,.0f} | ".replace(",", " ") in doc, row["phase_type"]
        assert f"| {row['fraction_of_ceiling']:.0%} |".replace("%", " %") in doc, row["phase_type"]


def test_the_timing_window_runs_warmup_untimed_and_at_least_one_timed_step():
    import time

    from cppomdp_rl.bench.timing import rate

    calls, synced = [], []
    step = lambda: (calls.append(time.perf_counter()), time.sleep(0.01))  # noqa: E731
    per_second = rate(step, per_step=3, seconds=0.0, warmup=2, sync=lambda: synced.append(len(calls)))
    assert len(calls) == 3 and synced == [2, 3]  # two warm-up steps, then one timed, synced at both edges
    assert 3 / 0.05 < per_second < 3 / 0.009  # one 10 ms step of 3 units, the warm-up not counted
