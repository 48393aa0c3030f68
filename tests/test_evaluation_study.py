"""Evaluation studies (cppomdp_rl/studies/evaluation_study.py): `python -m cppomdp_rl.cli.evaluate -m +study=NAME`
writes one row per job, then the table and page; a re-run evaluates nothing; a row made with another
config is refused, naming the key; the committed page is what the committed rows generate."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from _pipeline import cli, tree_digest
from omegaconf import OmegaConf

from cppomdp_rl.studies.evaluation_study import variant_order, write_table

REPO = Path(__file__).resolve().parent.parent
STUDY = "belief_planner"


def study(*extra: str, root: Path):
    return cli("-m", f"+study={STUDY}", "n_test=4", "num_envs=4", f"study.results_dir={root / 'results'}",
               f"study.page={root / 'pages'}", f"hydra.sweep.dir={root / 'multirun'}", *extra,
               cwd=REPO, module="cppomdp_rl.cli.evaluate")  # cwd: the CJCC rows name the committed runs


@pytest.mark.e2e
def test_belief_planner_study_end_to_end_then_evaluates_nothing(tmp_path):
    p = study("+study/belief_planner=cjcc_s0,cc,oc_oracle_drift32", root=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    out = tmp_path / "results" / STUDY
    rows = json.loads((out / "results.json").read_text())
    assert (rows["n_test"], rows["num_envs"], rows["seed"]) == (4, 4, 7)
    # Rows by task, drift, then the study's variant order (cc before cjcc_s0 whatever the command's order).
    assert [(r["task"], r["drift_power"], r["variant"]) for r in rows["rows"]] == [
        ("debris", 2.0, "cc"), ("debris", 2.0, "cjcc_s0"), ("debris", 32.0, "oc_oracle"),
        ("muling", 2.0, "cc"), ("muling", 2.0, "cjcc_s0"), ("muling", 32.0, "oc_oracle")]
    learned = rows["rows"][1]
    assert learned["information"] == "CJCC sender (cjcc_debris_s0)" and learned["robot"] == "belief"
    assert learned["transmissions_per_comm_slot"] == 1.0 and learned["episodes"] == 4
    assert rows["rows"][2]["robot"] == "oracle"
    page = (tmp_path / "pages" / f"{STUDY}.md").read_text()
    assert page.count("\n| ") == 1 + 6 and "| muling | 32 | OC | oracle |" in page
    assert "rows added by this call: debris_drift2_cc, debris_drift2_cjcc_s0" in (out / "PROVENANCE.md").read_text()

    before = tree_digest(tmp_path / "results")
    p = study("+study/belief_planner=cjcc_s0,cc,oc_oracle_drift32", root=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert p.stdout.count("already done") == 6 and "0 new row(s)" in p.stdout
    assert tree_digest(tmp_path / "results") == before  # no row, table or PROVENANCE entry changed

    p = study("+study/belief_planner=cc", "n_test=8", root=tmp_path)
    assert p.returncode == 2 and "n_test=4 (the study: 8)" in p.stderr and "debris_drift2_cc.json holds" in p.stderr
    assert tree_digest(tmp_path / "results") == before


def test_every_variant_is_swept_and_names_its_row(tmp_path):
    files = sorted(v.stem for v in (REPO / "conf" / "study" / STUDY).glob("*.yaml"))
    assert sorted(variant_order(STUDY)) == files  # each variant file is in the sweep, once
    labels = set()
    for f in files:
        v = OmegaConf.load(REPO / "conf" / "study" / STUDY / f"{f}.yaml")
        drift = v.get("env", {}).get("drift_power", 2.0)
        assert f == v.study.variant + ("_drift32" if drift == 32 else "")
        labels.add((v.study.variant, drift))
    assert len(labels) == len(files)  # with the swept task: one row file per job


def test_a_study_row_needs_its_label_and_a_folder_name():
    from cppomdp_rl.cli.evaluate import EvaluateConfig, run
    from cppomdp_rl.studies.evaluation_study import EvaluationStudyConfig

    with pytest.raises(ValueError, match="study.information=''"):
        run(EvaluateConfig(n_test=1, num_envs=1, study=EvaluationStudyConfig(name="x", variant="cc")))
    with pytest.raises(ValueError, match="study.variant='a/b'"):
        run(EvaluateConfig(n_test=1, num_envs=1, study=EvaluationStudyConfig(name="x", variant="a/b", information="CC")))


@pytest.mark.results
def test_committed_page_and_table_are_what_the_rows_generate(tmp_path):
    out = REPO / "experiments" / "results" / STUDY
    if not (out / "rows").is_dir():
        pytest.skip("no committed rows")
    import shutil

    shutil.copytree(out / "rows", tmp_path / STUDY / "rows")
    page = REPO / "docs" / "results" / f"{STUDY}.md"
    write_table(STUDY, tmp_path / STUDY, tmp_path / "page.md")
    assert (tmp_path / STUDY / "results.json").read_text() == (out / "results.json").read_text()
    body = lambda text: text.split("\n", 3)[3]  # noqa: E731 (the first lines link to where the rows are)
    assert body((tmp_path / "page.md").read_text()) == body(page.read_text()), \
        f"{page} is stale: run `python -m cppomdp_rl.cli.evaluate -m +study={STUDY}`"


@pytest.mark.parametrize("own_grids", [True, False])
def test_the_page_names_the_seed_only_when_the_rows_played_it(own_grids, tmp_path):
    """With run_test_grids every row plays its run's own test grids, so `seed` was not used."""
    rows = tmp_path / STUDY / "rows"
    rows.mkdir(parents=True)
    config = {"n_test": 4, "num_envs": 4, "seed": 7, "run_test_grids": own_grids}
    figures = {"n_step_p50": 30.0, "n_step_mean": 31.0, "n_step_p95": 45.0,
               "success_rate": 1.0, "transmissions_per_comm_slot": 0.0, "collisions_per_comm_slot": 0.0}
    labels = {"task": "debris", "drift_power": 2.0, "information": "cc", "robot": "oracle", "variant": "cc"}
    (rows / "cc.json").write_text(json.dumps({"labels": labels, "figures": figures, "config": config}))
    write_table(STUDY, tmp_path / STUDY, tmp_path / "page.md")
    table = json.loads((tmp_path / STUDY / "results.json").read_text())
    assert ("seed" in table) is (not own_grids)
    assert ("seed 7" in (tmp_path / "page.md").read_text()) is (not own_grids)
