"""A sweep's runs as one CSV, a plot of N_step against the swept values and a seeds-pooled table.

Every `results.json` below the directory is one row; the swept keys are the config keys whose
values differ between rows. Writes <dir>/report.csv and <dir>/report.png, and <dir>/report.md:
one row per setting (the swept values other than the seed), seeds pooled, with the IQM of N_step
and the success rate, each with a 95 % stratified bootstrap interval (studies/seed_stats.py).
The command: `python -m cppomdp_rl.cli.report` (cppomdp_rl/cli/report.py).
"""

from __future__ import annotations

import csv
import json
from collections import Counter
from pathlib import Path

from ..config.keys import HOW_RUN, flatten

METRICS = ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95", "success_rate",
           "transmissions_per_comm_slot", "collisions_per_comm_slot")


def collect(root: Path) -> tuple[list[dict], list[str]]:
    runs = sorted(root.rglob("results.json"))
    if not runs:
        raise ValueError(f"no results.json under {str(root)!r}: is it a multirun directory of finished runs?")
    rows, configs = [], []
    for path in runs:
        row, cfg = read_run(path)
        rows.append(row)
        configs.append(cfg)
    # A key that some records lack was added to the schema after them, with a default that keeps the
    # old behaviour (as a study's re-run compares, studies/compare.py): it is not a swept dimension.
    shared = set.intersection(*(set(c) for c in configs))
    swept = sorted(k for k in shared if k not in HOW_RUN and len({json.dumps(c[k]) for c in configs}) > 1)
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


IDENTITY = ("experiment", "strategy.", "env.channel", "env.task", "study.", "seed")  # not swept dimensions


def plot(rows: list[dict], swept: list[str], path: Path) -> None:
    """N_step median (bars: 25th-75th), transmissions and collisions per communication slot against
    the first numeric swept key, one line per experiment and value of the other swept keys; seeds of
    one setting are averaged."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    dims = [k for k in swept if not k.startswith(IDENTITY)]
    numeric = [k for k in dims if all(isinstance(r.get(k), (int, float)) and not isinstance(r.get(k), bool)
                                      for r in rows)]
    x_key = numeric[0] if numeric else None
    others = [k for k in dims if k != x_key]
    # A line's label: its experiment and the keys where it differs from the most common value, so a
    # study of unrelated variants reads as what each variant changes.
    common = {k: Counter(json.dumps(r.get(k)) for r in rows).most_common(1)[0][0] for k in others}
    lines: dict = {}
    for r in rows:
        label = ", ".join([r["experiment"], *(f"{k}={r.get(k)}" for k in others
                                              if len(others) == 1 or json.dumps(r.get(k)) != common[k])])
        # No numeric key: each setting is one point at its own place (its seeds averaged there), not
        # runs strung along a continuous axis
        x = r[x_key] if x_key else list(dict.fromkeys(lines) | {label: None}).index(label)
        lines.setdefault(label, {}).setdefault(x, []).append(r)
    panels = [("n_step_p50", "$N_{step}$ median (bars: 25th–75th)"), ("transmissions_per_comm_slot",
              "transmissions / comm slot"), ("collisions_per_comm_slot", "collisions / comm slot")]
    ncol = 3 if max(map(len, lines), default=0) < 45 else 1
    legend_rows = -(-len(lines) // ncol)
    row_in = 0.16  # inches per legend row at fontsize 7
    height = 3.8 + row_in * legend_rows  # the legend, below the panels, gets room of its own
    fig, axes = plt.subplots(1, 3, figsize=(13, height))
    for label, by_x in lines.items():
        xs = sorted(by_x)
        for ax, (key, _) in zip(axes, panels):
            y = [np.mean([r[key] for r in by_x[x]]) for x in xs]
            if key == "n_step_p50":
                lo = [y_ - np.mean([r["n_step_p25"] for r in by_x[x]]) for x, y_ in zip(xs, y)]
                hi = [np.mean([r["n_step_p75"] for r in by_x[x]]) - y_ for x, y_ in zip(xs, y)]
                ax.errorbar(xs, y, yerr=[lo, hi], marker="o", capsize=3, label=label)
            else:
                ax.plot(xs, y, marker="o", label=label)
    for ax, (_, ylabel) in zip(axes, panels):
        ax.set_xlabel(x_key or "setting (legend)")
        if not x_key:
            ax.set_xticks(range(len(lines)))
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, (row_in * legend_rows + 0.15) / height, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def seeds_pooled(rows: list[dict], swept: list[str]) -> str:
    """Markdown: per setting (swept keys but the seed), the seeds pooled with bootstrap intervals."""
    import numpy as np

    from . import seed_stats

    keys = [k for k in swept if k != "seed"]
    groups: dict = {}
    for r in rows:
        groups.setdefault(tuple(json.dumps(r.get(k)) for k in keys), []).append(r)  # lists are values too
    head = " | ".join(keys) or "setting"
    lines = [f"| {head} | experiment | seeds | IQM N_step [95 % CI] | success [95 % CI] |",
             "|" + "---|" * (len(keys or [0]) + 4)]
    for values, group in groups.items():
        samples = [np.load(Path(r["run_dir"]) / "n_step_test.npy") for r in group]
        cells = " | ".join(str(json.loads(v)) for v in values) or "all runs"
        lines.append(f"| {cells} | {group[0]['experiment']} | {len(group)} | "
                     f"{seed_stats.fmt(seed_stats.iqm_ci(samples))} | "
                     f"{seed_stats.fmt(seed_stats.success_ci(samples, group[0]['K']), percent=True)} |")
    return "\n".join(lines) + "\n"


def write(root: Path, md: bool = True) -> tuple[list[dict], list[str]]:
    """report.csv, report.png and (md) report.md, seeds pooled, of the runs below `root`."""
    rows, swept = collect(root)
    with open(root / "report.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        w.writerows([{**r, "run_dir": str(Path(r["run_dir"]).relative_to(root))} for r in rows])
    plot(rows, swept, root / "report.png")
    if md:
        (root / "report.md").write_text(seeds_pooled(rows, swept))
    return rows, swept


def write_study(name: str, root: Path, page: Path | None) -> None:
    """A study's report.csv and report.png in `root` (its kept runs), and its page (studies/page.py)."""
    from .curves import write_figure
    from .page import study_page

    write(root, md=False)
    write_figure(root)  # where the runs have learning curves (budget.curve_n_test)
    if page is not None:
        page.parent.mkdir(parents=True, exist_ok=True)
        page.write_text(study_page(name, root, page))
