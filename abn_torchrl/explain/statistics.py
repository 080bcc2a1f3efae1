"""Uncertainty of per-state scores: percentile bootstrap intervals and paired comparisons.

States are not independent: the states of one DQN are consecutive frames of a few dozen episodes.
With ``clusters`` (an episode id per state, unique across runs) the bootstrap resamples whole
episodes (a cluster bootstrap), and a resample's mean is the sum of the picked episodes' values over
their number of states. With ``strata`` (a run id per state) the resampling happens within each
run, so each resample keeps every run's episodes (a stratified bootstrap). Without ``clusters``
every state is its own cluster.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import wilcoxon


def _labels(values: np.ndarray, labels, name: str) -> np.ndarray:
    if labels is None:
        return np.arange(len(values)) if name == "clusters" else np.zeros(len(values), dtype=int)
    labels = np.asarray(labels)
    if labels.shape != values.shape:
        raise ValueError(f"{name} must give one label per value, shape {values.shape}, got {labels.shape}")
    return labels


def _resampled_means(values: np.ndarray, strata: np.ndarray, clusters: np.ndarray, n_boot: int,
                     seed: int) -> np.ndarray:  # fmt: skip
    rng = np.random.default_rng(seed)
    total, count = np.zeros(n_boot), np.zeros(n_boot)
    for stratum in np.unique(strata):
        inside = strata == stratum
        ids, members = np.unique(clusters[inside], return_inverse=True)
        sums = np.bincount(members, weights=values[inside], minlength=len(ids))
        sizes = np.bincount(members, minlength=len(ids)).astype(float)
        picks = rng.integers(0, len(ids), size=(n_boot, len(ids)))
        total += sums[picks].sum(axis=1)
        count += sizes[picks].sum(axis=1)
    return total / count


def _check_nesting(strata: np.ndarray, clusters: np.ndarray) -> None:
    pairs = np.unique(np.stack([clusters.astype(str), strata.astype(str)]), axis=1)
    if len(np.unique(pairs[0])) != pairs.shape[1]:
        raise ValueError("every cluster must lie in one stratum (make episode ids unique across runs)")


def bootstrap_mean(values, strata=None, n_boot: int = 2000, level: float = 0.95, seed: int = 0,
                   clusters=None) -> dict:  # fmt: skip
    """Mean of ``values`` with its percentile bootstrap interval: ``{"mean", "low", "high"}``.

    Args:
        values: (N,) per-state scores.
        strata: (N,) run of each state; resampled within each (default: one stratum).
        n_boot: resamples.
        level: coverage of the interval.
        seed: of the resampling.
        clusters: (N,) episode of each state, unique across strata; whole episodes are resampled
            (default: every state its own cluster).
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or len(values) < 2:
        raise ValueError(f"need a 1-D array of at least 2 values, got shape {values.shape}")
    strata, clusters = _labels(values, strata, "strata"), _labels(values, clusters, "clusters")
    _check_nesting(strata, clusters)
    means = _resampled_means(values, strata, clusters, n_boot, seed)
    tail = 100 * (1 - level) / 2
    return {"mean": float(values.mean()), "low": float(np.percentile(means, tail)),
            "high": float(np.percentile(means, 100 - tail))}  # fmt: skip


def cluster_means(values, clusters) -> np.ndarray:
    """Mean of ``values`` per cluster, in the order of the sorted cluster ids."""
    values = np.asarray(values, dtype=float)
    ids, members = np.unique(_labels(values, clusters, "clusters"), return_inverse=True)
    return np.bincount(members, weights=values, minlength=len(ids)) / np.bincount(members, minlength=len(ids))


def paired_comparison(a, b, strata=None, n_boot: int = 2000, level: float = 0.95, seed: int = 0,
                      clusters=None) -> dict:  # fmt: skip
    """``a - b`` on the same states: the mean difference with its (cluster) bootstrap interval, and
    the two-sided Wilcoxon signed-rank p-value (``None`` when every difference is zero).

    With ``clusters`` the Wilcoxon test runs on the per-cluster (per-episode) mean differences,
    which are closer to independent than the states are; without, on the per-state differences.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"paired values need the same shape, got {a.shape} and {b.shape}")
    difference = bootstrap_mean(a - b, strata, n_boot, level, seed, clusters)
    tested = a - b if clusters is None else cluster_means(a - b, clusters)
    p_value = float(wilcoxon(tested).pvalue) if np.any(tested != 0) else None
    return {"mean_difference": difference["mean"], "low": difference["low"], "high": difference["high"],
            "wilcoxon_p": p_value, "wilcoxon_pairs": len(tested)}  # fmt: skip
