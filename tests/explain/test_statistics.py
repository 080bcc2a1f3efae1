"""Bootstrap intervals and paired comparisons of per-state scores."""

from __future__ import annotations

import numpy as np
import pytest

from abn_torchrl.explain.statistics import bootstrap_mean, paired_comparison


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
