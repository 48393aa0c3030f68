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
        ax.plot(x, c["mean"], lw=1.2, label=tag)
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
