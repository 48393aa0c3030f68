"""The reproduction as a study (conf/study/reproduce.yaml, cppomdp_rl/studies/reproduction.py): the pooled
summary from kept runs, and one setting end to end at the smoke budget: trained, kept, summarized,
its provenance recorded; run again, nothing trains."""

import json
from pathlib import Path

import numpy as np
import pytest
from _pipeline import cli, compose_cfg, tree_digest

from cppomdp_rl.studies.reproduction import summarize


def test_summary_pools_the_kept_runs(tmp_path):
    for strategy, center in (("cjcc", 30), ("cc", 50), ("rc", 70)):
        for seed in range(2 if strategy == "cjcc" else 1):
            d = tmp_path / f"{strategy}_muling_s{seed}"
            d.mkdir(parents=True)
            n = np.clip(np.random.default_rng(seed).integers(center - 10, center + 10, 400), 1, 100)
            np.save(d / "n_step_test.npy", n.astype(np.int16))
            ev = {c: float(np.median(n)) for c in ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50",
                                                     "n_step_p75", "n_step_p95")}
            (d / "results.json").write_text(json.dumps({
                "evaluation": {**ev, "success_rate": float((n < 100).mean())}, "phases": [{"episodes": 1}],
                "train_wall_s": 1.0, "config": {"env": {"K": 100}}}))
    (tmp_path / "not_a_setting_s0").mkdir()  # another folder is not a row
    (tmp_path / "not_a_setting_s0" / "results.json").write_text("{}")
    summarize(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    assert [line.split(" | ")[1] for line in md.splitlines()[2:5]] == ["CJCC", "CJCC", "CC"]  # the table's order
    row = next(line for line in md.splitlines() if line.startswith("| muling | CJCC | 2 |"))
    assert row.endswith("| 100% [100%, 100%] | 100% [100%, 100%] |")  # every CJCC episode beats every CC / RC one
    from scipy import stats

    pooled = np.concatenate([np.load(tmp_path / f"cjcc_muling_s{s}" / "n_step_test.npy") for s in (0, 1)])
    iqm = stats.trim_mean(pooled, 0.25)
    point, lo, hi = (float(v) for v in row.split("|")[4].replace("[", "").replace("]", "").replace(",", "").split())
    assert point == round(iqm, 1) and lo <= iqm <= hi and hi - lo < 3


def test_seeds_pooled_in_one_row_must_share_the_horizon(tmp_path):
    for seed, K in ((0, 100), (1, 50)):
        d = tmp_path / f"cjcc_muling_s{seed}"
        d.mkdir()
        np.save(d / "n_step_test.npy", np.full(10, 30, dtype=np.int16))
        ev = {c: 30.0 for c in ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95")}
        (d / "results.json").write_text(json.dumps({
            "evaluation": {**ev, "success_rate": 1.0}, "phases": [{"episodes": 1}], "train_wall_s": 1.0,
            "config": {"env": {"K": K}}}))
    with pytest.raises(ValueError, match=r"cjcc_muling_s1: env.K=50 .* env.K=100"):
        summarize(tmp_path)


def test_oracle_planner_row_is_measured_on_n_test_at_seed_0_only():
    first = compose_cfg("+study=reproduce", "+study/reproduce=oc_debris", "seed=0")
    later = compose_cfg("+study=reproduce", "+study/reproduce=oc_debris", "seed=2")
    assert (first.budget.planner_n_test, later.budget.planner_n_test) == (0, 1000)
    assert (first.study.run, later.study.run, first.budget.name) == ("oc_debris_s0", "oc_debris_s2", "laptop")
    assert compose_cfg("+study=paper_budget", "+study/reproduce=cjcc_muling").budget.robot_episodes == 100_000


@pytest.mark.e2e
def test_one_setting_end_to_end_then_nothing_trains(tmp_path):
    args = ("-m", "+study=reproduce", "+study/reproduce=cc_debris", "seed=0", "budget=smoke", "study.runs_dir=runs",
            "study.results_dir=results", "study.page=pages")
    p = cli(*args, cwd=tmp_path, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    out = tmp_path / "results" / "reproduce"
    assert (out / "cc_debris_s0" / "checkpoints" / "policy.pt").is_file()
    assert (out / "summary.md").read_text().count("| debris | CC | 0 |") == 1
    assert (out / "n_step_boxplots.png").is_file() and (tmp_path / "pages" / "reproduce.md").is_file()
    assert "runs kept by this call: cc_debris_s0" in (out / "PROVENANCE.md").read_text()

    before = tree_digest(out)
    p = cli(*args[:-3], "study.runs_dir=elsewhere", "study.results_dir=results", "study.page=pages", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert "reproduce/cc_debris_s0: already done" in p.stdout
    assert not (tmp_path / "elsewhere" / "reproduce" / "cc_debris_s0").exists()
    assert tree_digest(out) == before  # no second provenance entry, same summary and figures


def test_a_summary_that_does_not_import_is_rejected_naming_the_key():
    import pytest

    with pytest.raises(ValueError, match=r"study.summary='cppomdp_rl.studies.reproduction:nothing' is invalid"):
        compose_cfg("+study=reproduce", "study.summary=cppomdp_rl.studies.reproduction:nothing")
