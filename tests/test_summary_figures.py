"""The reproduction summary's figures, seeds pooled: Fig. 6 (one figure, per-seed medians marked),
Figs. 7–8 (heatmaps averaged over seeds), Fig. 5 (training curves pooled, phase boundaries);
checked on hand-made samples, and end to end through the reproduction's summary
(cppomdp_rl/studies/reproduction.py)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cppomdp_rl.training import figures


@pytest.fixture(autouse=True)
def close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


def test_boxplot_grid_pools_the_seeds_and_marks_each_seed_median(tmp_path):
    rng = np.random.default_rng(0)
    a = [rng.integers(10, 40, 300), rng.integers(30, 90, 200)]
    b = [rng.integers(50, 100, 250)]
    fig = figures.boxplot_grid({"debris": {"CJCC": a, "CC": b}, "muling": {"CJCC": a[:1]}}, tmp_path / "f.png", "t")
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
    debris, muling = fig.axes[:2]
    assert [t.get_text() for t in debris.get_xticklabels()] == ["CJCC\n2 seeds", "CC\n1 seed"]
    marks = {line.get_gid(): line for line in debris.lines if (line.get_gid() or "").startswith("seed_medians")}
    assert list(marks["seed_medians:CJCC"].get_ydata()) == [np.median(a[0]), np.median(a[1])]
    assert list(marks["seed_medians:CC"].get_ydata()) == [np.median(b[0])]
    assert all(abs(x - 1) < 0.25 for x in marks["seed_medians:CJCC"].get_xdata())  # over their own box
    # The box's median line is the median of the pooled episodes, not a median of medians.
    pooled = np.median(np.concatenate(a))
    medians = [line for line in debris.lines if line.get_color() == "white"]
    assert list(medians[0].get_ydata()) == [pooled, pooled]
    assert pooled != np.median([np.median(x) for x in a])
    assert muling.get_title() == "muling"


def test_heatmap_grid_averages_the_seeds(tmp_path):
    v1, v2 = np.zeros((12, 12)), np.zeros((12, 12))
    v1[0, 0], v2[0, 0], v2[5, 3] = 1.0, 0.5, 0.5
    blocks = np.arange(9, dtype=float).reshape(3, 3) / 36
    fig = figures.heatmap_grid({"debris": {"CC": [v1, v2], "OC": [np.zeros((12, 12))]}}, tmp_path / "v.png", "t")
    (image,) = fig.axes[0].get_images()
    assert np.array_equal(image.get_array(), (v1 + v2) / 2)
    assert image.get_array()[0, 0] == 0.75  # row 0 (the start row) is the image's bottom row
    assert image.origin == "lower"
    assert fig.axes[1].get_images() == [] and "nothing delivered" in [t.get_text() for t in fig.axes[1].texts]
    fig = figures.heatmap_grid({"muling": {"CJCC": [blocks]}}, tmp_path / "b.png", "t", annotate=True)
    assert [t.get_text() for t in fig.axes[0].texts][:3] == ["0%", "3%", "6%"]


def test_pooled_curve_pools_each_window_over_seeds():
    s0, s1 = np.arange(1, 101), np.arange(101, 231)  # the second seed's extra episodes are cut
    c = figures.pooled_curve([s0, s1], 50)
    assert c["episode"] == [50, 100]
    first = np.concatenate([s0[:50], s1[:50]])
    assert c["mean"][0] == first.mean() == 75.5
    assert (c["p25"][0], c["p75"][0]) == (np.percentile(first, 25), np.percentile(first, 75))
    assert figures.pooled_curve([s0[:10], s1], 50)["episode"] == [10]  # window capped by the shortest seed


def test_training_curve_grid_marks_the_phase_boundaries(tmp_path):
    rng = np.random.default_rng(1)
    run = lambda: {"r1_robot": rng.integers(20, 100, 400), "r1_sensors": rng.integers(20, 100, 300),  # noqa: E731
                   "r2_robot": rng.integers(20, 100, 400)}
    fig = figures.training_curve_grid({"debris": {"CJCC": [run(), run()], "CC": [{"r1_robot": rng.integers(20, 100, 400)}]}},
                                      tmp_path / "c.png", "t")
    cjcc, cc = fig.axes[:2]
    boundaries = [line.get_xdata()[0] for line in cjcc.lines if line.get_gid() == "phase_boundary"]
    assert boundaries == [400, 700]  # after 400 robot episodes, then 300 sensor episodes
    assert [t.get_text() for t in cjcc.texts] == ["r1_robot", "r1_sensors", "r2_robot"]
    assert not [line for line in cc.lines if line.get_gid() == "phase_boundary"]
    assert cjcc.get_title() == "CJCC · debris (2 seeds)"


def fake_run(d: Path, center: int, seed: int, curves: bool) -> None:
    d.mkdir(parents=True)
    rng = np.random.default_rng(seed)
    n = np.clip(rng.integers(center - 10, center + 10, 300), 1, 100)
    np.save(d / "n_step_test.npy", n.astype(np.int16))
    visits = rng.random((12, 12))
    blocks = rng.random(9)
    ev = {c: float(np.median(n)) for c in ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75",
                                             "n_step_p95")}
    (d / "results.json").write_text(json.dumps({
        "evaluation": {**ev, "success_rate": float((n < 100).mean()),
                       "heatmap_visits": (visits / visits.sum()).tolist(), "heatmap_blocks": (blocks / blocks.sum()).tolist()},
        "oracle_planner": {**ev, "success_rate": 1.0}, "phases": [{"episodes": 1}], "train_wall_s": 1.0,
        "config": {"env": {"K": 100}}}))
    if curves:
        np.savez_compressed(d / "training_curves.npz", r1_robot=rng.integers(20, 100, 200).astype(np.int16))


@pytest.mark.parametrize("curves", [True, False], ids=["with_curves", "older_runs"])
def test_summary_writes_the_pooled_figures(tmp_path, curves, capsys):
    from cppomdp_rl.studies.reproduction import summarize

    for task in ("debris", "muling"):
        for strategy, center in (("oc", 30), ("cc", 50), ("rc", 70)):
            for seed in range(2):
                fake_run(tmp_path / f"{strategy}_{task}_s{seed}", center, seed, curves)
    summarize(tmp_path)
    pngs = sorted(f.name for f in tmp_path.glob("*.png"))
    expected = ["heatmaps_blocks.png", "heatmaps_visits.png", "n_step_boxplots.png"]
    assert pngs == sorted(expected + ["training_curves.png"] * curves)
    assert ("0 of 12 runs kept training_curves.npz" in capsys.readouterr().out) != curves


def test_a_runs_figures_show_a_box_at_K_and_a_one_point_curve(tmp_path):
    """At the smoke budget every test episode may hit K = 100 and the curve may hold one window:
    the median is also a marker (a box of one value has no height) and a lone point is drawn."""
    import numpy as np

    from cppomdp_rl.training import figures

    fig = figures.boxplot({"CJCC": [100] * 16, "oracle planner": list(range(20, 36))}, tmp_path / "b.png", "t")
    ax = fig.axes[0]
    markers = [line for line in ax.lines if line.get_marker() == "o"]
    assert len(markers) == 1 and list(markers[0].get_ydata()) == [100.0, 27.5]
    assert ax.get_ylim()[1] > 100  # the box at K is inside the axes, not on their edge
    fig = figures.training_curve([("r1_robot", {"episode": [16], "mean": [90.0], "p25": [80.0], "p75": [100.0]})],
                                 tmp_path / "c.png", "t")
    line = fig.axes[0].lines[0]
    assert line.get_marker() == "o" and np.array_equal(line.get_ydata(), [90.0])


def test_report_puts_each_setting_at_one_place_with_its_seeds_averaged(tmp_path, monkeypatch):
    """No numeric swept key: two seeds of one setting are one point, not two runs joined by a line."""
    import matplotlib.pyplot as plt

    from cppomdp_rl.studies import report

    rows = [{"experiment": "cc_debris", "seed": s, "n_step_p50": m, "n_step_p25": m - 5, "n_step_p75": m + 5,
             "transmissions_per_comm_slot": 1.0, "collisions_per_comm_slot": 0.0} for s, m in ((0, 40), (1, 50))]
    rows.append({**rows[0], "experiment": "rc_debris", "n_step_p50": 60, "n_step_p25": 55, "n_step_p75": 65})
    saved = {}
    monkeypatch.setattr(plt.Figure, "savefig", lambda self, *a, **k: saved.setdefault("fig", self))
    report.plot(rows, ["experiment", "seed"], tmp_path / "report.png")
    ax = saved["fig"].axes[0]
    points = {c.get_label(): c.lines[0].get_xydata().tolist() for c in ax.containers}
    assert points == {"cc_debris": [[0.0, 45.0]], "rc_debris": [[1.0, 60.0]]}, points
