"""experiments/headline.py: the README's headline table is generated from the committed results."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "experiments"))
import headline  # noqa: E402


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
    assert rows[0].startswith("| independent | ε uniform | 0.00 / 0.000 | 40 [40–40], 50.0% | – | – |"), rows
    assert rows[1].startswith("| QMIX | ALOHA | 0.30 / 0.000 | 25 [20–30], 50.0% (2) | – | – | 10 |"), rows
    assert len(rows) == 2
