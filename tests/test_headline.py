"""experiments/headline.py: the README's headline table is generated from the committed results."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "experiments"))
import headline  # noqa: E402

pytestmark = pytest.mark.results


def test_committed_headline_table_is_up_to_date():
    assert headline.main(["--check"]) == 0, "run python experiments/headline.py and commit the result"


def fake_run(root: Path, name: str, n_step: list[int], success: float) -> None:
    d = root / name
    d.mkdir(parents=True)
    np.save(d / "n_step_test.npy", np.asarray(n_step, dtype=np.int16))
    (d / "results.json").write_text(json.dumps({"evaluation": {"episodes": len(n_step), "success_rate": success}}))


def test_learned_cell_pools_the_seeds(tmp_path):
    fake_run(tmp_path, "cc_muling_s0", [10] * 50, 1.0)
    fake_run(tmp_path, "cc_muling_s1", [100] * 150, 0.0)
    fake_run(tmp_path, "cc_muling_s2_extra", [10], 1.0)  # another setting's prefix: s2_extra is still a seed dir
    cell = headline.learned(tmp_path, "cc_muling")
    assert cell.startswith("100 [10–100], ") and cell.endswith(", 3 seeds"), cell
    assert headline.learned(tmp_path, "oc_muling") == "not trained yet"


def test_splice_needs_both_markers():
    assert headline.spliced(f"a\n{headline.START}\nold\n{headline.END}\nb", "new\n") == \
        f"a\n{headline.START}\nnew\n{headline.END}\nb"
    with pytest.raises(ValueError, match="headline:start"):
        headline.spliced("no markers", "x")


def test_readme_table_is_the_page_table_without_the_columns_it_leaves_out():
    full, short = headline.table(), headline.table(leave_out=headline.README_LEAVES_OUT)
    assert all(col in full.splitlines()[2] for col, _, _ in headline.BUDGETS)
    assert not any(col in short.splitlines()[2] for col in headline.README_LEAVES_OUT)
    for long_row, short_row in zip(full.splitlines()[2:], short.splitlines()[2:], strict=True):
        assert long_row.count("|") == short_row.count("|") + len(headline.README_LEAVES_OUT)


def fake_djcc_run(root: Path, study: str, name: str, task: str, sensors: dict, n_step: list[int],
                  tx: float, budget: str = "laptop") -> None:
    d = root / study / name
    d.mkdir(parents=True)
    np.save(d / "n_step_test.npy", np.asarray(n_step, dtype=np.int16))
    (d / "results.json").write_text(json.dumps({
        "strategy": "djcc", "scenario": task, "train_wall_s": 600.0,
        "config": {"sensors": sensors, "budget": {"name": budget, "n_test": len(n_step)}},
        "evaluation": {"episodes": len(n_step), "success_rate": 0.5, "transmissions_per_comm_slot": tx,
                       "collisions_per_comm_slot": 0.0}}))


def test_team_variant_names_learner_credit_and_exploration():
    assert headline.team_variant({"sensors": {}}) == ("independent", "ε uniform")  # runs older than the keys
    assert headline.team_variant({"sensors": {"learner": "qmix", "credit": "window",
                                              "explore_probs": [0.9, 0.1]}}) == ("QMIX", "ALOHA")
    assert headline.team_variant({"sensors": {"learner": "independent", "credit": "difference"}}) == \
        ("difference", "ε uniform")


def test_team_table_groups_runs_by_variant_and_task(tmp_path, monkeypatch):
    monkeypatch.setattr(headline, "RESULTS", tmp_path)
    qmix = {"learner": "qmix", "credit": "window", "explore_probs": [0.9, 0.1]}
    fake_djcc_run(tmp_path, "reproduce", "djcc_debris_s0", "debris", {}, [40] * 10, 0.0)
    fake_djcc_run(tmp_path, "djcc_team", "djcc_debris_qmix_s0", "debris", qmix, [20] * 10, 0.2)
    fake_djcc_run(tmp_path, "djcc_team", "djcc_debris_qmix_s1", "debris", qmix, [30] * 10, 0.4)
    fake_djcc_run(tmp_path, "djcc_team", "djcc_muling_qmix_s0", "muling", qmix, [50] * 10, 0.1,
                  budget="paper")  # another budget: left out
    rows = [r for r in headline.team_table().splitlines() if r.startswith("| ") and "---" not in r][1:]
    assert rows[0].startswith("| independent | ε uniform | 0.00 / 0.000 | 40 [40–40], 50.0% (1) | – | – |"), rows
    assert rows[1].startswith("| QMIX | ALOHA | 0.30 / 0.000 | 25 [20–30], 50.0% (2) | – | – | 10 |"), rows
    fake_djcc_run(tmp_path, "djcc_team", "djcc_debris_qmix_s2", "debris", qmix, [30] * 10, 0.4)
    rows = [r for r in headline.team_table().splitlines() if r.startswith("| ") and "---" not in r][1:]
    assert "| 30 [20–30], 50.0% | – |" in rows[1], rows  # the study's seed count goes without saying
    assert len(rows) == 2


def fake_paper_run(root: Path, study: str, name: str, median: int, success: float, minutes: float = 30.0) -> None:
    d = root / study / name
    d.mkdir(parents=True)
    np.save(d / "n_step_test.npy", np.full(20, median, dtype=np.int16))
    (d / "results.json").write_text(json.dumps({
        "train_wall_s": 60.0 * minutes, "eval_wall_s": 60.0, "oracle_planner": {"n_step_p50": median - 1},
        "evaluation": {"episodes": 20, "success_rate": success}}))


def targets_rows(tmp_path) -> dict[str, tuple[str, str]]:
    (tmp_path / "belief_planner").mkdir(exist_ok=True)
    (tmp_path / "belief_planner" / "results.json").write_text(json.dumps({"rows": [
        {"task": "muling", "robot": "belief", "drift_power": 2.0, "information": info, "success_rate": 0.5}
        for info in ("CC", "RC")]}))
    rows = [r.split(" | ") for r in headline.targets_table().splitlines() if r.startswith("| ") and "---" not in r]
    return {r[0].lstrip("| "): (r[1], r[2].rstrip(" |")) for r in rows[1:]}


def test_targets_are_judged_on_the_committed_runs(tmp_path, monkeypatch):
    monkeypatch.setattr(headline, "RESULTS", tmp_path)
    medians = {"debris": dict(oc=30, cjcc=32, djcc=40, cc=36, rc=42),  # DJCC > CC: the order breaks
               "muling": dict(oc=21, cjcc=26, djcc=30, cc=32, rc=39)}
    for task, by in medians.items():
        for s, m in by.items():
            fake_paper_run(tmp_path, "paper_budget", f"{s}_{task}_s0", m, 0.8 if (s, task) == ("cc", "muling") else 0.95,
                           minutes=50.0 if s in ("cjcc", "djcc") else 5.0)
    rows = targets_rows(tmp_path)
    assert rows["OC median: muling ≤ 22, debris ≤ 30"] == ("21 (oracle planner 20), 30", "met")
    assert rows["muling success ≥ 90 %: CJCC / DJCC / CC / RC"][1] == "**missed**: CC"
    assert "(belief planner on CC / RC: 50.0 / 50.0 %)" in rows["muling success ≥ 90 %: CJCC / DJCC / CC / RC"][0]
    fake_paper_run(tmp_path, "paper_targets_left", "cc_muling_s0", 30, 0.92)  # the counted CC, RC not yet
    assert "count" not in targets_rows(tmp_path)["muling success ≥ 90 %: CJCC / DJCC / CC / RC"][0]
    fake_paper_run(tmp_path, "paper_targets_left", "rc_muling_s0", 35, 0.85)
    measured, judged = targets_rows(tmp_path)["muling success ≥ 90 %: CJCC / DJCC / CC / RC"]
    assert measured.endswith("(belief planner on CC / RC: 50.0 / 50.0 %; with the count of targets left: 92.0 / 85.0 %)")
    assert judged == "**missed**: CC"  # judged on the specification's observation, not the counted runs
    assert rows["debris: OC ≤ CJCC ≤ DJCC < CC < RC"] == ("30 / 32 / 40 / 36 / 42", "**missed**")
    assert rows["muling: OC ≤ CJCC ≤ DJCC < CC < RC"] == ("21 / 26 / 30 / 32 / 39", "met")
    assert rows["train ≤ 60 min a JCC setting, ≤ 8 min a benchmark"][1] == "met"
    assert not any(k.startswith("`make reproduce`") for k in rows)  # no hour-budget runs: not judged
    # the same setting with QMIX buoys below CC mends the debris order; a 61-minute JCC run misses the time
    fake_paper_run(tmp_path, "djcc_team_paper", "djcc_debris_qmix_window_aloha_s0", 34, 0.97)
    fake_paper_run(tmp_path, "paper_budget", "cjcc_muling_s1", 26, 0.95, minutes=61.0)
    hour_medians = {"debris": dict(oc=30, cjcc=35, djcc=38, cc=40, rc=45),  # the paper's order
                    "muling": dict(oc=25, cjcc=45, djcc=60, cc=55, rc=80)}  # DJCC > CC: the order breaks
    for task, by in hour_medians.items():
        for s, m in by.items():
            if (task, s) != ("debris", "rc"):
                fake_paper_run(tmp_path, "reproduce_hour2", f"{s}_{task}_s0", m, 0.4 if s == "rc" else 0.9,
                               minutes=5.0)
    assert not any(k.startswith("`make reproduce`") for k in targets_rows(tmp_path))  # a setting is missing
    fake_paper_run(tmp_path, "reproduce_hour2", "rc_debris_s0", 45, 0.9, minutes=5.0)
    rows = targets_rows(tmp_path)
    assert rows["debris: OC ≤ CJCC ≤ DJCC < CC < RC"] == ("30 / 32 / 40 / 36 / 42 (QMIX buoys: DJCC 34)",
                                                          "**missed**; met with QMIX buoys")
    assert rows["train ≤ 60 min a JCC setting, ≤ 8 min a benchmark"] == (
        "JCC 50–61, benchmarks 5–5 min (one thread, two runs at a time)", "**missed**")
    assert rows["`make reproduce` ≤ 60 min on 2 cores"] == ("60 core-min: 30 min", "met")  # 10 × (5 + 1) min
    assert rows["`make reproduce`: muling success ≥ 50 %: CJCC / DJCC / CC / RC"] == (
        "90.0 / 90.0 / 90.0 / 40.0 %", "**missed**: RC")
    assert rows["`make reproduce`: CJCC muling median ≤ 40"] == ("45", "**missed**")
    assert rows["`make reproduce`, debris: OC ≤ CJCC ≤ DJCC < CC < RC"] == ("30 / 35 / 38 / 40 / 45", "met")
    assert rows["`make reproduce`, muling: OC ≤ CJCC ≤ DJCC < CC < RC"] == ("25 / 45 / 60 / 55 / 80", "**missed**")


def test_targets_wait_for_every_setting(tmp_path, monkeypatch):
    monkeypatch.setattr(headline, "RESULTS", tmp_path)
    fake_paper_run(tmp_path, "paper_budget", "oc_muling_s0", 21, 1.0)
    (tmp_path / "paper_budget" / "cc_muling_s0").mkdir()  # a run without results.json is not trained
    text = headline.targets_table()
    assert "judged once every setting is trained" in text and "cc_muling" in text and "oc_muling" not in text
