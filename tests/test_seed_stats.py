"""Seed statistics on hand-made samples: a known IQM and success rate inside their intervals, the
probability of improvement equal to the Mann-Whitney U."""

import numpy as np
import pytest
from scipy import stats

from cppomdp_rl import seed_stats


def test_iqm_of_a_known_sample_is_inside_a_narrow_interval():
    by_seed = [np.tile(np.arange(100), 30), np.tile(np.arange(100), 30) + 0]  # IQM of 0..99 = mean of 25..74
    point, lo, hi = seed_stats.iqm_ci(by_seed, resamples=400)
    assert point == pytest.approx(49.5)
    assert lo <= 49.5 <= hi and hi - lo < 3


def test_iqm_interval_moves_with_the_data_and_ignores_outliers():
    rng = np.random.default_rng(1)
    base = [rng.integers(20, 40, 2000) for _ in range(3)]
    shifted = [b + 10 for b in base]
    assert seed_stats.iqm_ci(shifted, resamples=300)[1] > seed_stats.iqm_ci(base, resamples=300)[2]
    with_outliers = [np.concatenate([b, [10_000] * 20]) for b in base]  # 1 % extreme values
    assert abs(seed_stats.iqm_ci(with_outliers, resamples=300)[0] - seed_stats.iqm_ci(base, resamples=300)[0]) < 1


def test_success_counts_episodes_shorter_than_K():
    by_seed = [np.array([10] * 75 + [100] * 25), np.array([50] * 25 + [100] * 75)]
    point, lo, hi = seed_stats.success_ci(by_seed, K=100, resamples=400)
    assert point == 0.5 and lo < 0.5 < hi


def test_probability_of_improvement_is_the_mann_whitney_u():
    rng = np.random.default_rng(0)
    x = [rng.integers(10, 60, 500) for _ in range(2)]
    y = [rng.integers(20, 80, 700)]
    point, lo, hi = seed_stats.prob_improvement(x, y, resamples=300)
    pooled = np.concatenate(x)
    assert point == pytest.approx(stats.mannwhitneyu(y[0], pooled).statistic / (pooled.size * y[0].size))
    assert lo < point < hi
    assert seed_stats.prob_improvement([np.full(50, 10)], [np.full(50, 20)], resamples=100) == (1.0, 1.0, 1.0)
    assert seed_stats.prob_improvement([np.full(50, 20)], [np.full(50, 20)], resamples=100)[0] == 0.5
    with pytest.raises(ValueError, match="integers"):
        seed_stats.prob_improvement([np.array([1.5, 2.0])], [np.array([3.0])])
