"""The paper's figures from a run's numbers: N_step boxplot (Fig. 6), heatmaps (Figs. 7–8),
training curve (Fig. 5). Matplotlib with the Agg backend, PNG files."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def boxplot(series: dict[str, list[float]], path: Path, title: str) -> plt.Figure:
    """Whiskers at the 5th/95th percentiles, box at the quartiles, line at the median."""
    fig, ax = plt.subplots(figsize=(1.4 + 1.1 * len(series), 3.6))
    ax.boxplot(list(series.values()), whis=(5, 95), showfliers=False, medianprops={"color": "white", "lw": 2},
               patch_artist=True, boxprops={"facecolor": "#3b6ea5"})
    ax.set_xticks(range(1, len(series) + 1), list(series.keys()))
    # The median also as a marker: a box of one value (every episode at K, say) has no height, and its
    # white median line alone would vanish
    medians = [float(np.median(v)) if len(v) else np.nan for v in series.values()]
    ax.plot(range(1, len(series) + 1), medians, **SEED_MARKER)
    top = max((max(v) for v in series.values() if len(v)), default=1)
    ax.set_ylim(0, top * 1.06 + 1)
    ax.set_ylabel("$N_{step}$")
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return fig


def heatmaps(visits: np.ndarray, blocks: np.ndarray, blocks_per_side: int, path: Path, title: str) -> plt.Figure:
    """Robot-location and transmitted-block frequencies; row 0 (the start row) at the bottom."""
    fig, axes = plt.subplots(1, 2, figsize=(7, 3.4))
    for ax, data, name in ((axes[0], visits, "robot location"),
                           (axes[1], blocks.reshape(blocks_per_side, blocks_per_side), "transmitted block")):
        im = ax.imshow(data, origin="lower", cmap="viridis")
        ax.set_title(name)
        ax.set_xticks([])
        ax.set_yticks([])
        fig.colorbar(im, ax=ax, fraction=0.046)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return fig


def training_curve(curves: list[tuple[str, dict]], path: Path, title: str) -> plt.Figure:
    """Mean N_step with the 25th–75th band, phases one after another on the episode axis."""
    fig, ax = plt.subplots(figsize=(7, 3.4))
    offset = 0
    for tag, c in curves:
        if not c["episode"]:
            continue
        x = np.asarray(c["episode"]) + offset
        ax.plot(x, c["mean"], lw=1.2, label=tag, marker="o" if len(x) < 3 else None, ms=4)  # a point shows
        ax.fill_between(x, c["p25"], c["p75"], alpha=0.25)
        offset = x[-1]
        ax.axvline(offset, color="grey", lw=0.5, alpha=0.5)
    ax.set_xlabel("training episode")
    ax.set_ylabel("$N_{step}$")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=3)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return fig


# ---------------------------------------------------------------------------- seeds pooled
# The reproduction summary's figures (cppomdp_rl/studies/reproduction.py): one panel per task × strategy,
# each built from a list with one entry per seed.
SEED_MARKER = {"marker": "o", "ms": 5, "ls": "none", "mfc": "#f2a541", "mec": "black", "mew": 0.6, "zorder": 3}


def boxplot_grid(samples: dict[str, dict[str, list[np.ndarray]]], path: Path, title: str) -> plt.Figure:
    """Fig. 6: one panel per task, one box per strategy over the seeds' test episodes pooled
    (whiskers at the 5th/95th percentiles, box at the quartiles, white line at the median), and
    each seed's own median as a marker (gid "seed_medians:<strategy>")."""
    tasks = [t for t, s in samples.items() if s]
    fig, axes = plt.subplots(1, len(tasks), figsize=(4.6 * len(tasks), 3.8), squeeze=False, sharey=True)
    for ax, task in zip(axes[0], tasks):
        names = list(samples[task])
        ax.boxplot([np.concatenate(samples[task][s]) for s in names], whis=(5, 95), showfliers=False, widths=0.6,
                   medianprops={"color": "white", "lw": 2}, patch_artist=True, boxprops={"facecolor": "#3b6ea5"})
        for i, s in enumerate(names, 1):
            medians = [float(np.median(x)) for x in samples[task][s]]
            dx = np.linspace(-0.18, 0.18, len(medians)) if len(medians) > 1 else np.zeros(1)
            ax.plot(i + dx, medians, gid=f"seed_medians:{s}", label="one seed's median" if i == 1 else None,
                    **SEED_MARKER)
        ax.set_xticks(range(1, len(names) + 1),
                      [f"{s}\n{len(samples[task][s])} seed{'s' * (len(samples[task][s]) > 1)}" for s in names])
        ax.set_title(task)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].set_ylabel("$N_{step}$")
    fig.suptitle(title)
    fig.tight_layout()
    fig.legend(*axes[0][0].get_legend_handles_labels(), fontsize=8, loc="upper right", frameon=False)
    fig.savefig(path, dpi=120)
    return fig


def mean_map(per_seed: list[np.ndarray]) -> np.ndarray:
    """The seeds' frequency maps averaged: each seed weighs the same."""
    return np.mean(np.stack([np.asarray(m, dtype=float) for m in per_seed]), 0)


def heatmap_grid(maps: dict[str, dict[str, list[np.ndarray]]], path: Path, title: str,
                 annotate: bool = False) -> plt.Figure:
    """Figs. 7–8: rows = tasks, columns = strategies, each panel the seeds' mean frequency map
    (row 0, the start row, at the bottom) on a colour scale shared by its row; `annotate` writes
    each cell's percentage (the 3 × 3 delivered-block maps). A map that is all zeros (nothing
    delivered: the oracle channel, or buoys that stay silent) is left blank with a note."""
    tasks = [t for t, s in maps.items() if s]
    cols = list(dict.fromkeys(s for t in tasks for s in maps[t]))
    fig, axes = plt.subplots(len(tasks), len(cols), figsize=(2.2 * len(cols) + 0.8, 2.3 * len(tasks)), squeeze=False)
    for r, task in enumerate(tasks):
        means = {s: mean_map(maps[task][s]) for s in cols if s in maps[task]}
        top = max((m.max() for m in means.values()), default=0) or 1
        im = None
        for c, s in enumerate(cols):
            ax = axes[r][c]
            ax.set_xticks([])
            ax.set_yticks([])
            if s not in means:
                ax.axis("off")
                continue
            m = means[s]
            n = len(maps[task][s])
            ax.set_title(f"{s} · {task} ({n} seed{'s' * (n > 1)})", fontsize=8)
            if not m.any():
                ax.text(0.5, 0.5, "nothing delivered", ha="center", va="center", transform=ax.transAxes, fontsize=8)
                continue
            im = ax.imshow(m, origin="lower", cmap="viridis", vmin=0, vmax=top)
            if annotate:
                for (y, x), v in np.ndenumerate(m):
                    ax.text(x, y, f"{v:.0%}", ha="center", va="center", fontsize=7,
                            color="black" if v > 0.6 * top else "white")
        if im is not None:
            fig.colorbar(im, ax=list(axes[r]), fraction=0.02, pad=0.01)
    fig.suptitle(title)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    return fig


def pooled_curve(per_seed: list[np.ndarray], window: int) -> dict:
    """Mean and 25th/75th percentiles of N_step over consecutive windows of episodes, the seeds'
    episodes of a window pooled; windows up to the shortest seed's length."""
    n = min(len(v) for v in per_seed)
    window = max(1, min(window, n)) if n else 1
    k = n // window
    if k == 0:
        return {"episode": [], "mean": [], "p25": [], "p75": []}
    w = np.concatenate([np.asarray(v[: k * window], dtype=float).reshape(k, window) for v in per_seed], 1)
    return {"episode": ((np.arange(k) + 1) * window).tolist(), "mean": w.mean(1).tolist(),
            "p25": np.percentile(w, 25, axis=1).tolist(), "p75": np.percentile(w, 75, axis=1).tolist()}


def training_curve_grid(curves: dict[str, dict[str, list[dict[str, np.ndarray]]]], path: Path,
                        title: str) -> plt.Figure:
    """Fig. 5 across seeds: one panel per task × strategy; per phase (in schedule order), the mean
    N_step of each window of training episodes with the 25th–75th band, the seeds' episodes of a
    window pooled (window: 1/40 of the phase, at least 50 episodes); phase boundaries dashed and
    named."""
    tasks = [t for t, s in curves.items() if s]
    cols = list(dict.fromkeys(s for t in tasks for s in curves[t]))
    fig, axes = plt.subplots(len(tasks), len(cols), figsize=(3.4 * len(cols), 2.8 * len(tasks)), squeeze=False,
                             sharey=True)
    for r, task in enumerate(tasks):
        for c, s in enumerate(cols):
            ax = axes[r][c]
            runs = curves[task].get(s)
            if not runs:
                ax.axis("off")
                continue
            offset = 0
            for tag in runs[0]:
                per_seed = [run[tag] for run in runs]
                pc = pooled_curve(per_seed, max(50, min(len(v) for v in per_seed) // 40))
                if not pc["episode"]:
                    continue
                x = np.asarray(pc["episode"]) + offset
                line, = ax.plot(x, pc["mean"], lw=1.2)
                ax.fill_between(x, pc["p25"], pc["p75"], alpha=0.25, color=line.get_color())
                ax.text(offset + (x[-1] - offset) / 2, 1.0, tag, transform=ax.get_xaxis_transform(), ha="center",
                        va="bottom", fontsize=6)
                if offset:
                    ax.axvline(offset, color="grey", lw=0.8, ls="--", gid="phase_boundary")
                offset = x[-1]
            ax.set_title(f"{s} · {task} ({len(runs)} seed{'s' * (len(runs) > 1)})", fontsize=8, pad=10)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
        axes[r][0].set_ylabel("$N_{step}$")
    for ax in axes[-1]:
        ax.set_xlabel("training episode", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return fig
