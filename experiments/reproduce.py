"""Train and evaluate all ten settings and write the paper's table and Fig. 6 boxplots.

    python experiments/reproduce.py [--budget fast] [--seeds 3] [--only cjcc_muling,...] [--extra key=value ...]

Runs go to experiments/runs/<setting>_s<seed>/ (skipped when their results.json exists, so an
interrupted reproduction continues); the summary goes to experiments/results/: summary.csv,
summary.md (N_step mean, 5/25/50/75/95 percentiles and success per setting and seed, the oracle
planner's row, the paper's medians beside them) and n_step_boxplot_<task>.png.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
STRATEGIES = ("oc", "cjcc", "djcc", "cc", "rc")
TASKS = ("debris", "muling")
PAPER_MEDIAN = {  # Fig. 6 as the text reports it
    ("muling", "oc"): "22", ("muling", "cjcc"): "26", ("muling", "djcc"): "30", ("muling", "cc"): "32",
    ("muling", "rc"): "39", ("debris", "oc"): "< 30", ("debris", "cc"): "57", ("debris", "rc"): "100 (fails > 50%)",
    ("debris", "cjcc"): "close to OC", ("debris", "djcc"): "close to OC",
}
COLS = ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95", "success_rate")


def run_setting(name: str, seed: int, budget: str, extra: list[str]) -> Path:
    run_dir = HERE / "runs" / f"{name}_s{seed}"
    if (run_dir / "results.json").is_file():
        return run_dir
    cmd = [sys.executable, "-m", "cppomdp_rl", f"+experiment={name}", f"budget={budget}", f"seed={seed}",
           "progress=false", f"hydra.run.dir={run_dir}", *extra]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    return run_dir


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--budget", default="fast")
    ap.add_argument("--seeds", type=int, default=3, help="seeds for CJCC and DJCC (benchmarks: 1)")
    ap.add_argument("--only", default="", help="comma-separated settings, e.g. cjcc_muling,cc_muling")
    ap.add_argument("--extra", nargs="*", default=[], help="more Hydra overrides for every run")
    a = ap.parse_args(argv)
    only = {s for s in a.only.split(",") if s}
    rows, series = [], {t: {} for t in TASKS}
    for task in TASKS:
        for strategy in STRATEGIES:
            name = f"{strategy}_{task}"
            if only and name not in only:
                continue
            for seed in range(a.seeds if strategy in ("cjcc", "djcc") else 1):
                run_dir = run_setting(name, seed, a.budget, a.extra)
                r = json.loads((run_dir / "results.json").read_text())
                rows.append({"task": task, "strategy": strategy.upper(), "seed": seed,
                             **{c: r["evaluation"][c] for c in COLS},
                             "paper_median": PAPER_MEDIAN[(task, strategy)],
                             "episodes_trained": sum(p["episodes"] for p in r["phases"]),
                             "train_wall_s": round(r["train_wall_s"])})
                series[task].setdefault(strategy.upper(), []).extend(np.load(run_dir / "n_step_test.npy").tolist())
                if strategy == "oc" and seed == 0:
                    rows.append({"task": task, "strategy": "oracle planner", "seed": seed,
                                 **{c: r["oracle_planner"][c] for c in COLS}, "paper_median": "",
                                 "episodes_trained": 0, "train_wall_s": 0})
    out = HERE / "results"
    out.mkdir(exist_ok=True)
    with open(out / "summary.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| task | strategy | seed | " + " | ".join(COLS) + " | paper median | episodes | train s |",
             "|" + "---|" * (len(COLS) + 6)]
    for r in rows:
        vals = [f"{r[c]:.2f}" if c.startswith("success") else f"{r[c]:.1f}" for c in COLS]
        lines.append(f"| {r['task']} | {r['strategy']} | {r['seed']} | " + " | ".join(vals)
                     + f" | {r['paper_median']} | {r['episodes_trained']} | {r['train_wall_s']} |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    from cppomdp_rl.training.figures import boxplot

    for task, s in series.items():
        if s:
            boxplot(s, out / f"n_step_boxplot_{task}.png", f"{task}: N_step on the test episodes")
    print(f"wrote {out / 'summary.csv'}, {out / 'summary.md'} and the boxplots")
    return 0


if __name__ == "__main__":
    sys.exit(main())
