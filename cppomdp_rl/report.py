"""Collect a sweep's runs into one CSV and a plot of N_step against the swept values.

    python -m cppomdp_rl -m +experiment=djcc_muling env.K_p=3,5,10 env.eta=0.5,1,2
    python -m cppomdp_rl.report multirun/djcc_muling/<time>
    python -m cppomdp_rl.report --study kp_eta     # a study's kept runs and docs/results/kp_eta.md
    python -m cppomdp_rl.report --study kp_eta --keep-from experiments/runs   # keep its finished runs first
    python -m cppomdp_rl.report --study paper_budget --pack-from ~/runs  # carry its stopped runs (carry.py)
    python -m cppomdp_rl.report --study paper_budget --pack-from ~/runs --exact  # from their last phase boundary

Every `results.json` below the directory is one row; the swept keys are the config keys whose
values differ between rows. Writes <dir>/report.csv and <dir>/report.png, and <dir>/report.md:
one row per setting (the swept values other than the seed), seeds pooled, with the IQM of N_step
and the success rate, each with a 95 % stratified bootstrap interval (cppomdp_rl.seed_stats).
"""

from __future__ import annotations

import csv
import json
import sys
from collections import Counter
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
    # A key that some records lack was added to the schema after them, with a default that keeps the
    # old behaviour (as a study's re-run compares, cppomdp_rl/study.py): it is not a swept dimension.
    shared = set.intersection(*(set(c) for c in configs))
    swept = sorted(k for k in shared if k not in ignore and len({json.dumps(c[k]) for c in configs}) > 1)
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
    """A study's report.csv and report.png in `root` (its kept runs), and its page (cppomdp_rl/study_page.py)."""
    from .study_curves import write_figure
    from .study_page import study_page

    write(root, md=False)
    write_figure(root)  # where the runs have learning curves (budget.curve_n_test)
    if page is not None:
        page.parent.mkdir(parents=True, exist_ok=True)
        page.write_text(study_page(name, root, page))


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("root", nargs="?", type=Path, help="a multirun directory (or a study's kept runs)")
    ap.add_argument("--study", help="a study's name: its kept runs (experiments/results/<study>) and its page "
                                    "(docs/results/<study>.md) are rewritten")
    ap.add_argument("--keep-from", type=Path, metavar="RUNS_DIR",
                    help="with --study: first keep the study's finished runs from RUNS_DIR/<study>/ (a study "
                         "still running, or trained in another checkout), with a PROVENANCE.md entry")
    ap.add_argument("--pack-from", type=Path, metavar="RUNS_DIR",
                    help="with --study: pack the study's stopped runs in RUNS_DIR/<study>/ without their replay "
                         "buffers into experiments/stopped/<study>/, where the study continues them (on any machine)")
    ap.add_argument("--exact", action="store_true",
                    help="with --pack-from: pack each run as it stood at its last phase boundary, so that it resumes "
                         "exactly (the partial phase is trained again)")
    a = ap.parse_args(argv)
    if (a.root is None) == (a.study is None):
        ap.error("give a directory or --study NAME")
    for flag, runs in (("--keep-from", a.keep_from), ("--pack-from", a.pack_from)):
        if runs is not None and (a.study is None or not (runs / a.study).is_dir()):
            ap.error(f"{flag} {runs}: needs --study NAME and a folder {runs}/<NAME>/")
    if a.exact and a.pack_from is None:
        ap.error("--exact goes with --pack-from RUNS_DIR")
    try:
        if a.study:
            from .config import StudyConfig

            where = StudyConfig()  # the default folders a study keeps its runs and its page in
            root, page = Path(where.results_dir) / a.study, Path(where.page) / f"{a.study}.md"
            from .study import collect, pack_stopped, study_summary, write_outputs

            summary = study_summary(a.study)
            if a.keep_from is not None:  # collect writes the report, the page and the summary
                kept = collect(a.study, a.keep_from, Path(where.results_dir), Path(where.page), summary,
                               command=f"python -m cppomdp_rl.report {' '.join(argv if argv is not None else sys.argv[1:])}",
                               stopped_root=Path(where.stopped_dir))
                print(f"kept {len(kept)} new run(s) in {root}: {', '.join(kept) or 'none'}; wrote {page}")
            if a.pack_from is not None:
                for run, at in pack_stopped(a.study, a.pack_from, Path(where.stopped_dir), a.exact):
                    if at is None:
                        print(f"not packed {run}: no checkpoints/phase_start.pt (still in its first phase, or trained by "
                              "a version that did not write it)")
                        continue
                    print(f"packed {run} into {Path(where.stopped_dir) / a.study / run} at {at['phase']}, episode "
                          f"{at['phase_episodes']} ({'exact' if at['exact'] else 'buffers of ' + ', '.join(at['buffers_lost']) + ' dropped'})")
            if a.keep_from is not None or a.pack_from is not None:
                return 0
            write_outputs(a.study, root, Path(where.page), summary)  # (reproduce's summary: the paper's table)
            print(f"wrote {root}/report.csv, {root}/report.png and {page}" + (f", and {summary}'s" if summary else ""))
            return 0
        rows, swept = write(a.root)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    root = a.root
    print(f"{len(rows)} runs, swept: {', '.join(swept) or 'nothing'}\nwrote {root / 'report.csv'}, "
          f"{root / 'report.md'} and {root / 'report.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
