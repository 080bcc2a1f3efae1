"""Uncertainty of per-state scores: percentile bootstrap intervals and paired comparisons.

States from several DQN seeds are resampled within their seed (a stratified bootstrap), so each
resample keeps every seed's share of the states.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import wilcoxon


def _resampled_means(values: np.ndarray, strata: np.ndarray | None, n_boot: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    strata = np.zeros(len(values), dtype=int) if strata is None else np.asarray(strata)
    total = np.zeros(n_boot)
    for stratum in np.unique(strata):
        group = values[strata == stratum]
        picks = rng.integers(0, len(group), size=(n_boot, len(group)))
        total += group[picks].sum(axis=1)
    return total / len(values)


def bootstrap_mean(values, strata=None, n_boot: int = 2000, level: float = 0.95, seed: int = 0) -> dict:
    """Mean of ``values`` with its percentile bootstrap interval: ``{"mean", "low", "high"}``."""
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or len(values) < 2:
        raise ValueError(f"need a 1-D array of at least 2 values, got shape {values.shape}")
    means = _resampled_means(values, strata, n_boot, seed)
    tail = 100 * (1 - level) / 2
    return {"mean": float(values.mean()), "low": float(np.percentile(means, tail)),
            "high": float(np.percentile(means, 100 - tail))}  # fmt: skip


def paired_comparison(a, b, strata=None, n_boot: int = 2000, level: float = 0.95, seed: int = 0) -> dict:
    """``a - b`` on the same states: the mean difference with its bootstrap interval, and the
    two-sided Wilcoxon signed-rank p-value (``None`` when every difference is zero)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"paired values need the same shape, got {a.shape} and {b.shape}")
    difference = bootstrap_mean(a - b, strata, n_boot, level, seed)
    p_value = float(wilcoxon(a, b).pvalue) if np.any(a != b) else None
    return {"mean_difference": difference["mean"], "low": difference["low"], "high": difference["high"],
            "wilcoxon_p": p_value}  # fmt: skip
