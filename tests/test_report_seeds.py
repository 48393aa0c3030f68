"""`report` pools the seeds of each setting of a sweep: IQM and success with bootstrap intervals."""

import json

import numpy as np
from scipy import stats

from cppomdp_rl.cli.report import main as report_main
from cppomdp_rl.studies import report

METRICS = {m: 1.0 for m in report.METRICS}


def fake_run(d, seed, k_p, n_step):
    d.mkdir(parents=True)
    np.save(d / "n_step_test.npy", np.asarray(n_step, dtype=np.int16))
    (d / "results.json").write_text(json.dumps({
        "experiment": "cc_muling", "seed": seed, "train_wall_s": 1.0, "evaluation": METRICS,
        "oracle_planner": {"n_step_p50": 27.0}, "config": {"seed": seed, "env": {"K": 100, "K_p": k_p}}}))


def test_report_md_pools_seeds_per_setting(tmp_path):
    rng = np.random.default_rng(0)
    samples = {(k_p, s): rng.integers(10 * k_p, 10 * k_p + 40, 300) for k_p in (3, 5) for s in (0, 1)}
    for i, ((k_p, s), n) in enumerate(samples.items()):
        fake_run(tmp_path / str(i), s, k_p, n)
    assert report_main([str(tmp_path)]) == 0
    rows = [line for line in (tmp_path / "report.md").read_text().splitlines() if line.startswith("| ")][1:]
    assert len(rows) == 2, rows  # one per K_p, the seeds pooled
    for k_p in (3, 5):
        row = next(r for r in rows if r.startswith(f"| {k_p} | cc_muling | 2 |"))
        pooled = np.concatenate([samples[(k_p, 0)], samples[(k_p, 1)]])
        iqm = stats.trim_mean(pooled, 0.25)
        point, lo, hi = (float(x) for x in row.split("|")[4].replace("[", "").replace("]", "").replace(",", "").split())
        assert point == round(iqm, 1) and lo <= iqm <= hi
        assert "| 100% [100%, 100%] |" in row  # every fake episode finished before K


def test_a_key_older_records_lack_is_not_a_swept_dimension(tmp_path):
    """Runs recorded before a schema key existed lack it: that is no setting of its own (the study's
    re-run makes the same choice), so K_p alone is swept and the seeds of one K_p pool together."""
    for i, (seed, k_p) in enumerate([(0, 3), (1, 3), (0, 5)]):
        fake_run(tmp_path / str(i), seed, k_p, [30] * 10)
    newer = json.loads((tmp_path / "0" / "results.json").read_text())
    newer["config"]["sensors"] = {"credit": "window"}  # a key added to the schema after runs 1 and 2
    (tmp_path / "0" / "results.json").write_text(json.dumps(newer))
    rows, swept = report.collect(tmp_path)
    assert swept == ["env.K_p", "seed"]
    assert report_main([str(tmp_path)]) == 0
    table = [line for line in (tmp_path / "report.md").read_text().splitlines() if line.startswith("| ")][1:]
    assert len(table) == 2 and table[0].startswith("| 3 | cc_muling | 2 |")
