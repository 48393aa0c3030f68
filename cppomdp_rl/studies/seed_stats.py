"""Seed statistics in the field's conventions (rliable, marl-eval): the interquartile mean (IQM)
of N_step and the success rate, each with a 95 % stratified bootstrap confidence interval, and the
probability of improvement of one setting over another.

Stratified: every seed is a stratum, and each resample redraws the test episodes within each seed
(scipy.stats.bootstrap resamples each of several samples independently), so every seed keeps its
weight. Percentile intervals: BCa's jackknife over 10^4-10^5 episodes costs more than it gives.
(rliable itself pins `arch < 8`, which does not import with pandas 3, so scipy does the work.)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import stats

RESAMPLES = 1000


def _pool(*samples: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.concatenate(samples, axis=axis)


def iqm(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Mean of the middle 50 % (scipy's trim_mean, 25 % cut at each end)."""
    return stats.trim_mean(x, 0.25, axis=axis)


def _ci(samples: Sequence[np.ndarray], statistic, seed: int, resamples: int) -> tuple[float, float, float]:
    samples = [np.asarray(s, dtype=float) for s in samples]
    point = float(statistic(*samples, axis=-1))
    if np.unique(np.concatenate(samples)).size <= 1:
        return point, point, point  # one value everywhere: every resample gives the point
    res = stats.bootstrap(samples, statistic, n_resamples=resamples, vectorized=True, method="percentile",
                          batch=100, rng=np.random.default_rng(seed))
    return point, float(res.confidence_interval.low), float(res.confidence_interval.high)


def iqm_ci(by_seed: Sequence[np.ndarray], seed: int = 0, resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """(IQM of the pooled episodes, 95 % CI low, high), episodes resampled within each seed."""
    return _ci(by_seed, lambda *s, axis=-1: iqm(_pool(*s, axis=axis), axis=axis), seed, resamples)


def success_ci(by_seed: Sequence[np.ndarray], K: int, seed: int = 0,
               resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """Fraction of episodes finished before K slots (N_step < K), with its stratified 95 % CI."""
    return _ci([np.asarray(s) < K for s in by_seed],
               lambda *s, axis=-1: _pool(*s, axis=axis).mean(axis=axis), seed, resamples)


def _counts(x: np.ndarray, values: int) -> np.ndarray:
    """[..., n] integers in [0, values) → [..., values] counts per row, in one bincount."""
    rows = x.reshape(-1, x.shape[-1]).astype(np.int64)
    offset = (np.arange(rows.shape[0]) * values)[:, None]
    return np.bincount((rows + offset).ravel(), minlength=rows.shape[0] * values).reshape(*x.shape[:-1], values)


def prob_improvement(x_by_seed: Sequence[np.ndarray], y_by_seed: Sequence[np.ndarray], seed: int = 0,
                     resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """P(X < Y) + ½ P(X = Y) for N_step (lower is better) of a random test episode of X against one
    of Y, with a 95 % CI; each seed of each setting is its own stratum.

    Counted from histograms, not with scipy's mannwhitneyu (the same U statistic): N_step is an
    integer in [0, K], so counting is exact, and mannwhitneyu's ranking takes ~25 s for 40 000
    episodes × 1 000 resamples on a 2-core CPU."""
    x_by_seed = [np.asarray(s) for s in x_by_seed]
    y_by_seed = [np.asarray(s) for s in y_by_seed]
    for s in (*x_by_seed, *y_by_seed):
        if s.size and (s.min() < 0 or not np.array_equal(s, np.round(s))):
            raise ValueError("prob_improvement counts N_step values: they must be integers >= 0")
    values = int(max(s.max() for s in (*x_by_seed, *y_by_seed) if s.size)) + 1
    n_x = len(x_by_seed)

    def statistic(*s, axis=-1):
        x, y = _pool(*s[:n_x], axis=axis), _pool(*s[n_x:], axis=axis)
        hx, hy = _counts(x, values), _counts(y, values)
        below = np.cumsum(hx, -1) - hx  # x strictly below each value
        return ((below + 0.5 * hx) * hy).sum(-1) / (x.shape[-1] * y.shape[-1])

    return _ci([*x_by_seed, *y_by_seed], statistic, seed, resamples)


def fmt(estimate: tuple[float, float, float], percent: bool = False) -> str:
    p, lo, hi = estimate
    return f"{p:.0%} [{lo:.0%}, {hi:.0%}]" if percent else f"{p:.1f} [{lo:.1f}, {hi:.1f}]"


__all__ = ["iqm", "iqm_ci", "success_ci", "prob_improvement", "fmt"]
