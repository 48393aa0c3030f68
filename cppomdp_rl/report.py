"""Collect a sweep's runs into one CSV and a plot of N_step against the swept values.

    python -m cppomdp_rl -m +experiment=djcc_muling env.K_p=3,5,10 env.eta=0.5,1,2
    python -m cppomdp_rl.report multirun/djcc_muling/<time>

Every `results.json` below the directory is one row; the swept keys are the config keys whose
values differ between rows. Writes <dir>/report.csv and <dir>/report.png, and <dir>/report.md:
one row per setting (the swept values other than the seed), seeds pooled, with the IQM of N_step
and the success rate, each with a 95 % stratified bootstrap interval (cppomdp_rl.seed_stats).
"""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

METRICS = ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95", "success_rate",
           "transmissions_per_comm_slot", "collisions_per_comm_slot")


def flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def collect(root: Path) -> tuple[list[dict], list[str]]:
    runs = sorted(root.rglob("results.json"))
    if not runs:
        raise ValueError(f"no results.json under {str(root)!r}: is it a multirun directory of finished runs?")
    rows, configs = [], []
    for path in runs:
        row, cfg = read_run(path)
        rows.append(row)
        configs.append(cfg)
    ignore = {"resume", "progress", "figures"}
    swept = sorted(k for k in configs[0] if k not in ignore and len({json.dumps(c.get(k)) for c in configs}) > 1)
    for row, cfg in zip(rows, configs):
        row.update({k: cfg.get(k) for k in swept})
    return rows, swept


def read_run(path: Path) -> tuple[dict, dict]:
    """(report row, flattened config) of one results.json; a ValueError naming the file if it is not
    a finished run's (truncated, or written by something else)."""
    try:
        r = json.loads(path.read_text())
        row = {"run_dir": str(path.parent), "experiment": r["experiment"], "seed": r["seed"],
               "train_wall_s": round(r["train_wall_s"], 1), **{m: r["evaluation"][m] for m in METRICS},
               "oracle_planner_n_step_p50": r["oracle_planner"]["n_step_p50"], "K": r["config"]["env"]["K"]}
        return row, flatten(r["config"])
    except (ValueError, KeyError, TypeError) as e:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        raise ValueError(f"{path} is not a finished run's results.json ({type(e).__name__}: {e})") from e


def plot(rows: list[dict], swept: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    x_key = swept[0] if swept else "run"
    groups: dict = {}
    for i, r in enumerate(rows):
        label = ", ".join(f"{k}={r[k]}" for k in swept[1:]) or "median"
        groups.setdefault(label, []).append((r.get(x_key, i), r["n_step_p50"], r["n_step_p25"], r["n_step_p75"]))
    for label, pts in groups.items():
        pts.sort(key=lambda p: p[0])
        xs = list(range(len(pts))) if not all(isinstance(p[0], (int, float)) for p in pts) else [p[0] for p in pts]
        ax.errorbar(xs, [p[1] for p in pts], yerr=[[p[1] - p[2] for p in pts], [p[3] - p[1] for p in pts]],
                    marker="o", capsize=3, label=label)
    ax.set_xlabel(x_key)
    ax.set_ylabel("$N_{step}$ median (bars: 25th–75th)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def seeds_pooled(rows: list[dict], swept: list[str]) -> str:
    """Markdown: per setting (swept keys but the seed), the seeds pooled with bootstrap intervals."""
    import numpy as np

    from . import seed_stats

    keys = [k for k in swept if k != "seed"]
    groups: dict = {}
    for r in rows:
        groups.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    head = " | ".join(keys) or "setting"
    lines = [f"| {head} | experiment | seeds | IQM N_step [95 % CI] | success [95 % CI] |",
             "|" + "---|" * (len(keys or [0]) + 4)]
    for values, group in groups.items():
        samples = [np.load(Path(r["run_dir"]) / "n_step_test.npy") for r in group]
        cells = " | ".join(str(v) for v in values) or "all runs"
        lines.append(f"| {cells} | {group[0]['experiment']} | {len(group)} | "
                     f"{seed_stats.fmt(seed_stats.iqm_ci(samples))} | "
                     f"{seed_stats.fmt(seed_stats.success_ci(samples, group[0]['K']), percent=True)} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    root = Path(argv[0])
    try:
        rows, swept = collect(root)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    fields = list(rows[0].keys())
    with open(root / "report.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    plot(rows, swept, root / "report.png")
    (root / "report.md").write_text(seeds_pooled(rows, swept))
    print(f"{len(rows)} runs, swept: {', '.join(swept) or 'nothing'}\nwrote {root / 'report.csv'}, "
          f"{root / 'report.md'} and {root / 'report.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
