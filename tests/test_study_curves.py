"""A study's learning curves (cppomdp_rl/studies/curves.py) read from hand-made results: the value at a
time budget is each seed's last checkpoint within it, at an episode budget its first checkpoint
past it, averaged over seeds."""

from __future__ import annotations

import json

import pytest

from cppomdp_rl.studies import curves as study_curves


def write_run(root, name, points, phases=1):
    """A kept run whose single phase has `points`: (episodes, seconds, median, success)."""
    curve = [{"episodes": e, "train_wall_s": t, "phase_wall_s": t, "n_step_mean": m, "n_step_p50": m,
              "success_rate": s} for e, t, m, s in points]
    result = {"phases": [{"episodes": points[-1][0], "curve": curve}]}
    (root / name).mkdir()
    (root / name / "results.json").write_text(json.dumps(result))


@pytest.fixture
def study(tmp_path):
    # "fast": 4 checkpoints in 4 min; "slow": the same episodes in 8 min, and better per episode.
    write_run(tmp_path, "cc_muling_fast_s0", [(100, 60, 90, 0.2), (200, 120, 70, 0.5), (300, 180, 60, 0.6),
                                              (400, 240, 50, 0.7)])
    write_run(tmp_path, "cc_muling_fast_s1", [(100, 60, 80, 0.4), (200, 120, 60, 0.7), (300, 180, 50, 0.8),
                                              (400, 240, 40, 0.9)])
    write_run(tmp_path, "cc_muling_slow_s0", [(100, 120, 60, 0.6), (200, 240, 40, 0.9), (300, 360, 35, 0.95),
                                              (400, 480, 30, 1.0)])
    write_run(tmp_path, "no_curve_s0", [(100, 60, 50, 0.5)])
    (tmp_path / "no_curve_s0" / "results.json").write_text(json.dumps({"phases": [{"episodes": 100}]}))
    return tmp_path


def test_groups_drop_the_seed_and_runs_without_a_curve(study):
    groups = study_curves.group_curves(study)
    assert list(groups) == ["cc_muling_fast", "cc_muling_slow"]
    assert [len(v) for v in groups.values()] == [2, 1]


def test_a_budget_reads_the_last_checkpoint_within_it(study):
    slow = study_curves.group_curves(study)["cc_muling_slow"][0]
    assert study_curves.value_at(slow, "minutes", 1.9) is None  # before its first checkpoint
    assert study_curves.value_at(slow, "minutes", 2.0) == (60, 0.6)
    assert study_curves.value_at(slow, "minutes", 5.9) == (40, 0.9)
    assert study_curves.value_at(slow, "episodes", 300) == (35, 0.95)
    assert study_curves.value_at(slow, "episodes", 250) == (35, 0.95)  # the first checkpoint past 250
    assert study_curves.value_at(slow, "episodes", 401) is None


def test_the_table_compares_at_equal_time_and_at_equal_episodes(study):
    lines = study_curves.section(study, "learning_curves.png")
    assert study_curves.budgets(study_curves.group_curves(study)) == ([2.0, 4.0], [100, 200, 400])
    fast = next(line for line in lines if line.startswith("| cc_muling_fast |"))
    slow = next(line for line in lines if line.startswith("| cc_muling_slow |"))
    # after 2 min: fast has 2 checkpoints (mean of 70, 60 · 50 %, 70 %); slow 1; after 400 episodes slow wins
    assert fast.split(" | ")[3:] == ["65 · 60%", "45 · 80%", "85 · 30%", "65 · 60%", "45 · 80% |"]
    assert slow.split(" | ")[2:] == ["50", "60 · 60%", "40 · 90%", "60 · 60%", "40 · 90%", "30 · 100% |"]
    assert lines[-2].endswith("(learning_curves.png)")


def test_the_figure_is_written_only_where_there_are_curves(study, tmp_path_factory):
    assert study_curves.write_figure(study).is_file()
    assert study_curves.write_figure(tmp_path_factory.mktemp("empty")) is None
    assert study_curves.section(tmp_path_factory.mktemp("empty2"), None) == []
