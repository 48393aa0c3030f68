"""Seed statistics on hand-made samples: a known IQM and success rate inside their intervals, the
probability of improvement equal to the Mann-Whitney U."""

import numpy as np
import pytest
from scipy import stats

from cppomdp_rl.studies import seed_stats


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


@pytest.mark.parametrize("trim", [0.1, 0.25])
def test_iqm_is_the_25_percent_trimmed_mean_of_an_asymmetric_sample(trim):
    """x = 0², 1², ..., 99² is skewed: each trim gives its own mean, and the IQM is the 25 % one
    (the mean of 25² ... 74²); a 10 % trim would give the mean of 10² ... 89²."""
    x = np.arange(100) ** 2
    cut = int(100 * trim)
    by_hand = np.mean([i * i for i in range(cut, 100 - cut)])
    assert stats.trim_mean(x, trim) == pytest.approx(by_hand)
    assert (seed_stats.iqm(x) == pytest.approx(by_hand)) == (trim == 0.25)
    assert seed_stats.iqm_ci([x[:50], x[50:]], resamples=200)[0] == pytest.approx(np.mean(x[25:75]))


def test_the_bootstrap_is_stratified_by_seed():
    """Seed A finishes every episode, seed B none. Resampled within each seed, every resample has
    half its episodes from each: the interval is the point. A bootstrap that pooled the seeds first
    would let the share move (sd ~ 0.011 for 2 000 episodes), and so would the interval."""
    K = 100
    by_seed = [np.full(1000, 10), np.full(1000, K)]
    assert seed_stats.success_ci(by_seed, K=K, resamples=400) == (0.5, 0.5, 0.5)
    assert seed_stats.iqm_ci(by_seed, resamples=400)[1:] == (55.0, 55.0)
    pooled = seed_stats.success_ci([np.concatenate(by_seed)], K=K, resamples=400)
    assert pooled[2] - pooled[1] > 0.02  # the same episodes as one stratum: a real interval


def test_success_interval_covers_the_true_rate_about_95_percent_of_the_time():
    """Coverage on a known distribution: 200 studies of 3 seeds × 200 episodes, success w.p. 0.3."""
    rng, K, p = np.random.default_rng(7), 100, 0.3
    covered = 0
    for i in range(200):
        by_seed = [np.where(rng.random(200) < p, 20, K) for _ in range(3)]
        _, lo, hi = seed_stats.success_ci(by_seed, K=K, seed=i, resamples=300)
        covered += lo <= p <= hi
    assert 0.88 <= covered / 200 <= 0.99, covered / 200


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
