"""A study's learning curves: the greedy test after every checkpoint (budget.curve_n_test), read
against episodes and against training time, seeds side by side.

Runs are grouped by their folder name less the seed (`<experiment>_<variant>_s<seed>`). A group's
value at a time T is, for each seed, its last checkpoint at or before T of training, then the mean
over the seeds: what each learner has after the same wall-clock budget of one thread (and after
the same episodes, at its first checkpoint past them). The times are read off the study's own runs (half of, and all of, the shortest run's training time), so
every run still trains at both and the text depends only on the kept files.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

FIGURE = "learning_curves.png"


def run_curve(result: dict) -> dict | None:
    """One run's curve over all its phases: episodes so far (all phases), training minutes, greedy
    N_step median and success; None for a run trained without budget.curve_n_test."""
    points, before = [], 0
    for phase in result["phases"]:
        for p in phase.get("curve", []):
            points.append((before + p["episodes"], p["train_wall_s"] / 60, p["n_step_p50"], p["success_rate"]))
        before += phase["episodes"]
    if not points:
        return None
    e, m, n, s = map(np.asarray, zip(*points))
    return {"episodes": e, "minutes": m, "median": n, "success": s}


def group_curves(root: Path) -> dict[str, list[dict]]:
    """{group: [curve per seed]} of the kept runs in `root` that have a curve, in name order."""
    groups: dict[str, list[dict]] = {}
    for path in sorted(Path(root).glob("*/results.json")):
        curve = run_curve(json.loads(path.read_text()))
        if curve is not None:
            groups.setdefault(re.sub(r"_s\d+$", "", path.parent.name), []).append(curve)
    return groups


def value_at(curve: dict, axis: str, x: float) -> tuple[float, float] | None:
    """(median, success) after a budget x: on "minutes", the run's last checkpoint within x (what
    that much training time gave); on "episodes", its first checkpoint at or past x (a chunk ends
    at the first whole batch past its episode count). None where the run has no such checkpoint."""
    if axis == "minutes":
        i = np.searchsorted(curve[axis], x + 1e-9, side="right") - 1
    else:
        i = int(np.searchsorted(curve[axis], x, side="left"))
    return None if not 0 <= i < len(curve[axis]) else (float(curve["median"][i]), float(curve["success"][i]))


def budgets(groups: dict[str, list[dict]]) -> tuple[list[float], list[int]]:
    """The minutes and episode counts the table reads: half of and all of the shortest run."""
    curves = [c for cs in groups.values() for c in cs]
    minutes = min(float(c["minutes"][-1]) for c in curves)
    episodes = min(int(c["episodes"][-1]) for c in curves)
    return [minutes / 2, minutes], [episodes // 4, episodes // 2, episodes]


def cell(curves: list[dict], axis: str, x: float) -> str:
    values = [v for v in (value_at(c, axis, x) for c in curves) if v is not None]
    if len(values) < len(curves):
        return "—"
    med, succ = np.mean(values, axis=0)
    return f"{med:.0f} · {succ:.0%}"


def section(root: Path, page_link: str | None) -> list[str]:
    """The page's learning-curve section (empty when no run has a curve)."""
    groups = group_curves(root)
    if not groups:
        return []
    minutes, episodes = budgets(groups)
    head = ([f"after {m:.1f} min" for m in minutes] + [f"after {e} episodes" for e in episodes])
    lines = ["## Learning curves", "",
             "The greedy test after every checkpoint (`budget.curve_n_test` episodes on the run's test grids), "
             "as *median N_step · success*, mean over the seeds, at the last checkpoint within each budget of "
             "training time of one thread, and at the first checkpoint past each budget of episodes. The times are half of and all of the shortest run's "
             "training time; episodes per minute is each group's mean training throughput.", "",
             "| group | seeds | episodes / min | " + " | ".join(head) + " |",
             "|---|---|---|" + "---|" * len(head)]
    for name, curves in groups.items():
        rate = np.mean([c["episodes"][-1] / c["minutes"][-1] for c in curves])
        cells = [cell(curves, "minutes", m) for m in minutes] + [cell(curves, "episodes", e) for e in episodes]
        lines.append(f"| {name} | {len(curves)} | {rate:,.0f} | " + " | ".join(cells) + " |")
    lines.append("")
    if page_link is not None:
        lines += [f"![greedy N_step median and success against episodes and training minutes]({page_link})", ""]
    return lines


def write_figure(root: Path) -> Path | None:
    """<root>/learning_curves.png: median N_step and success (rows) against episodes and training
    minutes (columns), one line per group (mean over seeds; the band spans the seeds)."""
    groups = group_curves(root)
    if not groups:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharey="row")
    for name, curves in groups.items():
        n = min(len(c["episodes"]) for c in curves)  # the checkpoints every seed reached
        stack = {k: np.stack([c[k][:n] for c in curves]) for k in ("episodes", "minutes", "median", "success")}
        for row, key in enumerate(("median", "success")):
            y = stack[key] * (100 if key == "success" else 1)
            for col, axis in enumerate(("episodes", "minutes")):
                x = stack[axis].mean(0)
                (line,) = axes[row, col].plot(x, y.mean(0), marker=".", label=name)
                axes[row, col].fill_between(x, y.min(0), y.max(0), color=line.get_color(), alpha=0.15)
    for col, label in enumerate(("episodes", "training minutes (one thread)")):
        axes[1, col].set_xlabel(label)
    axes[0, 0].set_ylabel("greedy N_step median")
    axes[1, 0].set_ylabel("success (%)")
    axes[0, 1].legend(fontsize=7)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(root) / FIGURE
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


__all__ = ["run_curve", "group_curves", "value_at", "budgets", "section", "write_figure", "FIGURE"]
