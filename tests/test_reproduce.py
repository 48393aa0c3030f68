"""experiments/reproduce.py without training ten settings: the pooled summary from kept runs, and
a run stopped before its first checkpoint set aside and started afresh."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def test_reproduce_summary_only_pools_the_kept_runs(tmp_path):
    runs = tmp_path / "runs"
    for strategy, center in (("cjcc", 30), ("cc", 50), ("rc", 70)):
        for seed in range(2 if strategy == "cjcc" else 1):
            d = runs / f"{strategy}_muling_s{seed}"
            d.mkdir(parents=True)
            n = np.clip(np.random.default_rng(seed).integers(center - 10, center + 10, 400), 1, 100)
            np.save(d / "n_step_test.npy", n.astype(np.int16))
            ev = {c: float(np.median(n)) for c in ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50",
                                                     "n_step_p75", "n_step_p95")}
            (d / "results.json").write_text(json.dumps({
                "evaluation": {**ev, "success_rate": float((n < 100).mean())}, "phases": [{"episodes": 1}],
                "train_wall_s": 1.0, "config": {"env": {"K": 100}}}))
    p = subprocess.run([sys.executable, str(ROOT / "experiments" / "reproduce.py"), "--summary-only", "--seeds", "2",
                        "--only", "cjcc_muling,cc_muling,rc_muling", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    md = (tmp_path / "summary.md").read_text()
    row = next(line for line in md.splitlines() if line.startswith("| muling | CJCC | 2 |"))
    assert row.endswith("| 100% [100%, 100%] | 100% [100%, 100%] |")  # every CJCC episode beats every CC / RC one
    from scipy import stats

    pooled = np.concatenate([np.load(runs / f"cjcc_muling_s{s}" / "n_step_test.npy") for s in (0, 1)])
    iqm = stats.trim_mean(pooled, 0.25)
    point, lo, hi = (float(v) for v in row.split("|")[4].replace("[", "").replace("]", "").replace(",", "").split())
    assert point == round(iqm, 1) and lo <= iqm <= hi and hi - lo < 3
    assert not (tmp_path / "PROVENANCE.md").exists()  # nothing trained: no provenance entry


def test_reproduce_sets_aside_a_run_stopped_before_its_first_checkpoint(tmp_path):
    sys.path.insert(0, str(ROOT / "experiments"))
    import reproduce

    stopped = tmp_path / "oc_debris_s0"
    stopped.mkdir()
    (stopped / "config.yaml").write_text("experiment: oc_debris\n")
    run_dir = reproduce.run_setting("oc_debris", 0, "smoke", ["budget.robot_episodes=8", "figures=false"], 1, tmp_path)
    assert (run_dir / "results.json").is_file()
    aside = [p for p in tmp_path.iterdir() if p.name.startswith("oc_debris_s0.incomplete-")]
    assert len(aside) == 1 and (aside[0] / "config.yaml").read_text() == "experiment: oc_debris\n"
