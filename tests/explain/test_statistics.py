"""Bootstrap intervals and paired comparisons of per-state scores."""

from __future__ import annotations

import numpy as np
import pytest

from abn_torchrl.explain.statistics import _resampled_means, bootstrap_mean, paired_comparison


def test_interval_brackets_the_mean_and_narrows_with_more_states():
    rng = np.random.default_rng(0)
    small, large = rng.normal(0.5, 0.1, 50), rng.normal(0.5, 0.1, 5000)
    a, b = bootstrap_mean(small), bootstrap_mean(large)
    assert a["low"] < a["mean"] < a["high"] and b["low"] < b["mean"] < b["high"]
    assert b["high"] - b["low"] < (a["high"] - a["low"]) / 5
    assert b["low"] < 0.5 < b["high"]


def test_stratified_resampling_keeps_each_group_share():
    values = np.r_[np.zeros(100), np.ones(10)]
    strata = np.r_[np.zeros(100), np.ones(10)]
    stratified = bootstrap_mean(values, strata)
    assert stratified["low"] == stratified["high"] == pytest.approx(10 / 110)
    assert bootstrap_mean(values)["high"] > bootstrap_mean(values)["low"]


def test_cluster_bootstrap_resamples_whole_episodes():
    rng = np.random.default_rng(2)
    episode_means = rng.normal(0.5, 0.2, 30)
    clusters = np.repeat(np.arange(30), 40)  # 30 episodes of 40 nearly identical states
    values = episode_means[clusters] + rng.normal(0, 0.01, len(clusters))
    naive, clustered = bootstrap_mean(values), bootstrap_mean(values, clusters=clusters)
    assert clustered["mean"] == naive["mean"]
    width = clustered["high"] - clustered["low"]
    assert width > 4 * (naive["high"] - naive["low"])  # 30 independent episodes, not 1200 states
    assert width == pytest.approx(2 * 1.96 * episode_means.std() / np.sqrt(30), rel=0.25)
    assert bootstrap_mean(values, clusters=np.arange(len(values)))["low"] == pytest.approx(naive["low"])


def test_cluster_resample_mean_weights_episodes_by_their_states():
    values = np.r_[np.ones(9), 0.0]
    clusters = np.r_[np.zeros(9), 1]  # a long episode of ones, a one-state episode of zero
    means = _resampled_means(values, np.zeros(10), clusters, 400, seed=0)
    np.testing.assert_allclose(np.unique(means), [0.0, 0.9, 1.0])  # one of each: 9 / 10, not (1 + 0) / 2


def test_clusters_must_lie_in_one_stratum_and_match_the_values():
    with pytest.raises(ValueError, match="one stratum"):
        bootstrap_mean(np.arange(4.0), strata=[0, 0, 1, 1], clusters=[0, 1, 1, 2])
    with pytest.raises(ValueError, match="one label per value"):
        bootstrap_mean(np.arange(4.0), clusters=[0, 1])


def test_paired_wilcoxon_runs_on_per_episode_differences():
    rng = np.random.default_rng(3)
    b = rng.uniform(0, 1, 400)
    clusters = np.repeat(np.arange(8), 50)
    a = b - 0.05 + rng.normal(0, 0.01, 400)
    per_state, per_episode = paired_comparison(a, b), paired_comparison(a, b, clusters=clusters)
    assert per_state["wilcoxon_pairs"] == 400 and per_episode["wilcoxon_pairs"] == 8
    assert per_episode["wilcoxon_p"] == pytest.approx(2 / 2**8)  # 8 negative episode means: the exact minimum
    assert per_episode["high"] < 0 and per_state["wilcoxon_p"] < per_episode["wilcoxon_p"]


def test_paired_comparison_detects_a_shift_and_reports_its_sign():
    rng = np.random.default_rng(1)
    b = rng.uniform(0, 1, 300)
    result = paired_comparison(b - 0.05 + rng.normal(0, 0.01, 300), b)
    assert result["high"] < 0 and result["wilcoxon_p"] < 1e-6
    assert paired_comparison(b, b)["wilcoxon_p"] is None


def test_bad_shapes_are_clear_errors():
    with pytest.raises(ValueError, match="same shape"):
        paired_comparison(np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="at least 2 values"):
        bootstrap_mean(np.zeros(1))
