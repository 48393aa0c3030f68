"""Train and evaluate all ten settings and write the paper's table and Figs. 5-8, seeds pooled.

    python experiments/reproduce.py [--budget laptop] [--seeds 3] [--bench-seeds 1] [--jobs 2]
                                    [--only cjcc_muling,...] [--extra key=value ...]
                                    [--runs-dir experiments/runs] [--out experiments/results]
                                    [--summary-only]

Runs go to <runs-dir>/<setting>_s<seed>/ (skipped when their results.json exists; one that holds a
checkpoint but no results is resumed from it, so an interrupted reproduction continues), `--jobs`
at a time with one torch thread each. The summary goes to <out>: summary.csv, summary.md (N_step mean, 5/25/50/75/95 percentiles and
success per setting and seed, the oracle planner's row, the paper's medians beside them; then
seeds pooled: IQM and success with stratified bootstrap CIs, the probability of improvement of
CJCC / DJCC over CC and RC, cppomdp_rl.seed_stats), the figures seeds pooled (n_step_boxplots.png:
Fig. 6; heatmaps_visits.png, heatmaps_blocks.png: Figs. 7-8; training_curves.png: Fig. 5, from the
runs' training_curves.npz), PROVENANCE.md (one entry per call: command, commit, machine, wall
time, runs trained) and, per run, runs/<setting>_s<seed>/ with its config, results, training
curves, figures and greedy policy weights: enough for
`python -m cppomdp_rl.evaluate run_dir=experiments/results/runs/<setting>_s<seed>`.
--summary-only rebuilds the summary from those kept runs without training anything.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from cppomdp_rl.study import keep as keep_run, set_aside_unstarted

HERE = Path(__file__).resolve().parent
STRATEGIES = ("oc", "cjcc", "djcc", "cc", "rc")
TASKS = ("debris", "muling")
PAPER_MEDIAN = {  # Fig. 6 as the text reports it
    ("muling", "oc"): "22", ("muling", "cjcc"): "26", ("muling", "djcc"): "30", ("muling", "cc"): "32",
    ("muling", "rc"): "39", ("debris", "oc"): "< 30", ("debris", "cc"): "57", ("debris", "rc"): "100 (fails > 50%)",
    ("debris", "cjcc"): "close to OC", ("debris", "djcc"): "close to OC",
}
COLS = ("n_step_mean", "n_step_p5", "n_step_p25", "n_step_p50", "n_step_p75", "n_step_p95", "success_rate")


RUNS = HERE / "runs"


def run_dir_of(name: str, seed: int, runs: Path = RUNS) -> Path:
    return runs / f"{name}_s{seed}"


def finished(name: str, seed: int, runs: Path = RUNS) -> bool:
    return (run_dir_of(name, seed, runs) / "results.json").is_file()


def run_setting(name: str, seed: int, budget: str, extra: list[str], threads: int, runs: Path = RUNS) -> Path:
    run_dir = run_dir_of(name, seed, runs)
    if finished(name, seed, runs):
        return run_dir
    set_aside_unstarted(run_dir)
    if (run_dir / "checkpoints" / "last.pt").is_file():  # interrupted: continue where it stopped
        cmd = [sys.executable, "-m", "cppomdp_rl", f"resume={run_dir}", "progress=false", f"threads={threads}"]
    else:
        cmd = [sys.executable, "-m", "cppomdp_rl", f"+experiment={name}", f"budget={budget}", f"seed={seed}",
               "progress=false", f"threads={threads}", f"hydra.run.dir={run_dir}"]
        if name.startswith("oc_"):  # the summary's oracle-planner row comes from the OC runs
            cmd.append("budget.planner_n_test=0")
        cmd += extra
    print("$", " ".join(cmd), flush=True)
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    with open(run_dir.parent / f"{name}_s{seed}.log", "a") as log:
        subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT)
    print(f"done {name}_s{seed}", flush=True)
    return run_dir


def keep(run_dir: Path, out: Path) -> None:
    """The small artefacts of a run, for the repository (not the replay-buffer checkpoint)."""
    keep_run(run_dir, out / "runs" / run_dir.name)


def summarize(settings: list[tuple[str, str, int]], out: Path) -> None:
    """summary.csv, summary.md (per seed, then seeds pooled with bootstrap CIs) and the figures,
    from the kept runs in <out>/runs/: rebuilding them needs no training (--summary-only)."""
    from cppomdp_rl import seed_stats

    rows, by_seed, visits, blocks, curves = [], {}, {}, {}, {}
    for task, strategy, seed in settings:
        run_dir = out / "runs" / f"{strategy}_{task}_s{seed}"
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
        if (run_dir / "training_curves.npz").is_file():  # runs from 24e063a on
            with np.load(run_dir / "training_curves.npz") as z:
                curves.setdefault(task, {}).setdefault(name, []).append({tag: z[tag] for tag in z.files})
        K = r["config"]["env"]["K"]
        if strategy == "oc" and seed == 0:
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
                     f"{seed_stats.fmt(seed_stats.success_ci(samples, K), percent=True)} | {better['cc']} | "
                     f"{better['rc']} |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    write_figures(by_seed, visits, blocks, curves, out)


def write_figures(by_seed: dict, visits: dict, blocks: dict, curves: dict, out: Path) -> None:
    """The paper's figures, seeds pooled: Fig. 6 (n_step_boxplots.png), Figs. 7–8
    (heatmaps_visits.png, heatmaps_blocks.png) and Fig. 5 (training_curves.png, from the runs that
    kept their training curves)."""
    from cppomdp_rl.training import figures as fg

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
        print(f"training curves: {kept} of {sum(len(v) for v in by_seed.values())} runs kept training_curves.npz "
              f"(runs written before it existed did not); training_curves.png {'has only those' if kept else 'not drawn'}")
    import matplotlib.pyplot as plt

    plt.close("all")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--budget", default="laptop")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (one torch thread each)")
    ap.add_argument("--seeds", type=int, default=3, help="seeds for CJCC and DJCC")
    ap.add_argument("--bench-seeds", type=int, default=1, help="seeds for the OC, CC and RC benchmarks")
    ap.add_argument("--only", default="", help="comma-separated settings, e.g. cjcc_muling,cc_muling")
    ap.add_argument("--extra", nargs="*", default=[], help="more Hydra overrides for every run")
    ap.add_argument("--runs-dir", type=Path, default=RUNS,
                    help="where the runs train (long runs: outside the work tree); default experiments/runs")
    ap.add_argument("--out", type=Path, default=HERE / "results", help="where the summary and kept runs go")
    ap.add_argument("--threads", type=int, default=0, help="torch threads per run (0: 1 when --jobs > 1)")
    ap.add_argument("--summary-only", action="store_true",
                    help="rebuild the summary and figures from the kept runs in --out; train nothing")
    a = ap.parse_args(argv)
    only = {s for s in a.only.split(",") if s}
    unknown = only - {f"{s}_{t}" for s in STRATEGIES for t in TASKS}
    if unknown:
        ap.error(f"--only: unknown setting(s) {sorted(unknown)}")
    if a.jobs < 1:
        ap.error(f"--jobs={a.jobs} is invalid: must be >= 1")
    if a.seeds < 1 or a.bench_seeds < 1:
        ap.error(f"--seeds={a.seeds} and --bench-seeds={a.bench_seeds} must be >= 1")
    settings = [(task, st, seed) for task in TASKS for st in STRATEGIES
                if not only or f"{st}_{task}" in only
                for seed in range(a.seeds if st in ("cjcc", "djcc") else a.bench_seeds)]  # the summary's order
    if a.summary_only:
        summarize(settings, a.out.resolve())
        print(f"wrote {a.out / 'summary.csv'}, {a.out / 'summary.md'} and the figures")
        return 0
    longest_first = sorted(settings, key=lambda r: r[1] not in ("cjcc", "djcc"))
    t0 = time.time()
    threads = a.threads or (1 if a.jobs > 1 else 0)
    runs = a.runs_dir.resolve()
    trained = [r for r in settings if not finished(f"{r[1]}_{r[0]}", r[2], runs)]
    with ThreadPoolExecutor(a.jobs) as pool:
        dirs = dict(zip(longest_first, pool.map(
            lambda r: run_setting(f"{r[1]}_{r[0]}", r[2], a.budget, a.extra, threads, runs), longest_first)))
    wall = time.time() - t0
    out = a.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    for r in settings:
        keep(dirs[r], out)
    summarize(settings, out)
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=HERE).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", "cppomdp_rl", "conf",
                            "experiments/reproduce.py", "pyproject.toml"], capture_output=True, text=True,
                           cwd=HERE.parent).stdout.strip()  # what can change a result; docs and tests cannot
    with open(out / "PROVENANCE.md", "a") as f:  # one entry per call: a later call may only add runs
        f.write(
            f"## {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n\n"
            f"command: `python experiments/reproduce.py {' '.join(argv if argv is not None else sys.argv[1:])}`\n\n"
            f"commit: {commit}{' (with uncommitted changes to the code or configs)' if dirty else ''}\n\n"
            f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
            f"{os.cpu_count()} CPUs; jobs={a.jobs}\n\n"
            f"runs trained by this call: {len(trained)} of {len(settings)}; their wall time: {wall / 60:.1f} min\n\n")
    print(f"wrote {out / 'summary.csv'}, {out / 'summary.md'}, PROVENANCE.md and the figures ({wall / 60:.1f} min)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
