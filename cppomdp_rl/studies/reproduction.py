"""The paper's table and figures from a reproduction study's kept runs (conf/study/reproduce.yaml,
conf/study/paper_budget.yaml): `study.summary` names `summarize`, which the study calls after its
page, and `python -m cppomdp_rl.cli.report --study reproduce` calls again without training anything.

Writes, in the study's results folder: summary.csv and summary.md (N_step mean, 5/25/50/75/95
percentiles and success per setting and seed, the oracle planner's row from the OC runs of seed 0,
the paper's medians beside them; then seeds pooled: IQM and success with stratified bootstrap CIs
and the probability of improvement of CJCC / DJCC over CC and RC, cppomdp_rl.studies.seed_stats) and the
figures, seeds pooled: n_step_boxplots.png (Fig. 6), heatmaps_visits.png and heatmaps_blocks.png
(Figs. 7-8), training_curves.png (Fig. 5).
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np

from ..envs.scenarios import SCENARIOS

STRATEGIES = ("oc", "cjcc", "djcc", "cc", "rc")  # the paper's order (Table II, Fig. 6), as PAPER_MEDIAN names them
TASKS = tuple(SCENARIOS)
PAPER_MEDIAN = {  # Fig. 6 as the paper's text reports it
    ("muling", "oc"): "22", ("muling", "cjcc"): "26", ("muling", "djcc"): "30", ("muling", "cc"): "32",
    ("muling", "rc"): "39", ("debris", "oc"): "< 30", ("debris", "cc"): "57", ("debris", "rc"): "100 (fails > 50%)",
    ("debris", "cjcc"): "close to OC", ("debris", "djcc"): "close to OC",
}
COLS = ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95", "success_rate")
RUN = re.compile(r"(?P<strategy>[a-z]+)_(?P<task>[a-z]+)_s(?P<seed>\d+)$")


def kept_settings(out: Path) -> list[tuple[str, str, int]]:
    """(task, strategy, seed) of every finished `<strategy>_<task>_s<seed>` run in `out`, in the
    table's order: task, then OC, CJCC, DJCC, CC, RC, then seed."""
    found = []
    for results in out.glob("*/results.json"):
        m = RUN.match(results.parent.name)
        if m and m["task"] in TASKS and m["strategy"] in STRATEGIES:
            found.append((m["task"], m["strategy"], int(m["seed"])))
    return sorted(found, key=lambda r: (TASKS.index(r[0]), STRATEGIES.index(r[1]), r[2]))


def summarize(out: Path) -> None:
    """summary.csv, summary.md and the figures from the kept runs in `out`."""
    from . import seed_stats

    out = Path(out)
    settings = kept_settings(out)
    if not settings:
        raise ValueError(f"{out}: no finished <strategy>_<task>_s<seed> run to summarize")
    rows, by_seed, visits, blocks, curves, horizon = [], {}, {}, {}, {}, {}
    for task, strategy, seed in settings:
        run_dir = out / f"{strategy}_{task}_s{seed}"
        r = json.loads((run_dir / "results.json").read_text())
        rows.append({"task": task, "strategy": strategy.upper(), "seed": seed,
                     **{c: r["evaluation"][c] for c in COLS},
                     "paper_median": PAPER_MEDIAN[(task, strategy)],
                     "episodes_trained": sum(p["episodes"] for p in r["phases"]),
                     "train_wall_s": round(r["train_wall_s"])})
        n_step = np.load(run_dir / "n_step_test.npy")
        by_seed.setdefault((task, strategy), []).append(n_step)
        name = strategy.upper()
        if "heatmap_visits" in r["evaluation"]:
            visits.setdefault(task, {}).setdefault(name, []).append(np.asarray(r["evaluation"]["heatmap_visits"]))
            b = np.asarray(r["evaluation"]["heatmap_blocks"])
            blocks.setdefault(task, {}).setdefault(name, []).append(b.reshape(*[int(round(b.size ** 0.5))] * 2))
        if (run_dir / "training_curves.npz").is_file():
            with np.load(run_dir / "training_curves.npz") as z:
                curves.setdefault(task, {}).setdefault(name, []).append({tag: z[tag] for tag in z.files})
        K = r["config"]["env"]["K"]  # success: N_step < K, per setting
        if horizon.setdefault((task, strategy), K) != K:
            raise ValueError(f"{run_dir}: env.K={K} but another seed of {strategy}_{task} has "
                             f"env.K={horizon[(task, strategy)]}; seeds pooled in one row must share K")
        if strategy == "oc" and seed == 0 and "oracle_planner" in r:
            rows.append({"task": task, "strategy": "oracle planner", "seed": seed,
                         **{c: r["oracle_planner"][c] for c in COLS}, "paper_median": "",
                         "episodes_trained": 0, "train_wall_s": 0})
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
    lines += ["", "Seeds pooled: interquartile mean (IQM) of N_step and success, with 95 % stratified bootstrap "
              "intervals (1 000 resamples of the test episodes within each seed: they measure test-episode noise, not the spread between seeds, which the per-seed rows show), and the probability that a "
              "test episode of the setting is shorter than one of CC / RC (ties count ½).", "",
              "| task | strategy | seeds | IQM N_step [95 % CI] | success [95 % CI] | P(shorter than CC) | "
              "P(shorter than RC) |", "|---|---|---|---|---|---|---|"]
    for (task, strategy), samples in by_seed.items():
        better = {b: seed_stats.fmt(seed_stats.prob_improvement(samples, by_seed[(task, b)]), percent=True)
                  if strategy in ("cjcc", "djcc") and (task, b) in by_seed else "" for b in ("cc", "rc")}
        lines.append(f"| {task} | {strategy.upper()} | {len(samples)} | {seed_stats.fmt(seed_stats.iqm_ci(samples))} | "
                     f"{seed_stats.fmt(seed_stats.success_ci(samples, horizon[(task, strategy)]), percent=True)} | {better['cc']} | "
                     f"{better['rc']} |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    write_figures(by_seed, visits, blocks, curves, out)


def write_figures(by_seed: dict, visits: dict, blocks: dict, curves: dict, out: Path) -> None:
    """Fig. 6 (n_step_boxplots.png), Figs. 7–8 (heatmaps_visits.png, heatmaps_blocks.png) and
    Fig. 5 (training_curves.png, from the runs that kept their training curves), seeds pooled."""
    import matplotlib.pyplot as plt

    from ..training import figures as fg

    samples = {t: {s.upper(): v for (task, s), v in by_seed.items() if task == t} for t in TASKS}
    fg.boxplot_grid(samples, out / "n_step_boxplots.png", "N_step on the test episodes, seeds pooled")
    if visits:
        fg.heatmap_grid(visits, out / "heatmaps_visits.png", "Robot location on the test episodes, mean over seeds")
        fg.heatmap_grid(blocks, out / "heatmaps_blocks.png", "Delivered block on the test episodes, mean over seeds",
                        annotate=True)
    if curves:
        fg.training_curve_grid(curves, out / "training_curves.png",
                               "Training N_step: mean and 25th–75th percentiles, seeds pooled")
    kept = sum(len(v) for t in curves.values() for v in t.values())
    if kept < sum(len(v) for v in by_seed.values()):
        print(f"training curves: {kept} of {sum(len(v) for v in by_seed.values())} runs kept training_curves.npz; "
              f"training_curves.png {'has only those' if kept else 'not drawn'}")
    plt.close("all")


__all__ = ["summarize", "kept_settings", "PAPER_MEDIAN", "STRATEGIES", "TASKS"]
