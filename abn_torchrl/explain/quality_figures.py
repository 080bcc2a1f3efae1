"""Figures of explanation quality: deletion / insertion curves (paper Fig. 6), a grid of example
maps per method, and the sanity check's original-against-randomised maps."""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from abn_torchrl.atomic import save_figure  # noqa: E402
from abn_torchrl.explain.figures import CMAP, input_to_rgb, overlay  # noqa: E402


def _save(fig, filename: Path) -> None:
    save_figure(fig, filename, bbox_inches="tight")
    plt.close(fig)


def save_causal_curves(filename: Path, curves: dict[str, np.ndarray], aucs: dict[str, np.ndarray], mode: str,
                       score_names: list[str], substrate: str) -> None:  # fmt: skip
    """Mean curves of every method on one axis per score: ``curves[method]`` is (n_points, K),
    ``aucs[method]`` the (K,) mean AUCs quoted in the legend; ``substrate`` names where deleted
    pixels go (or inserted ones come from)."""
    fig, axes = plt.subplots(1, len(score_names), figsize=(5.2 * len(score_names), 4.2), dpi=120, squeeze=False)
    for k, (ax, score) in enumerate(zip(axes[0], score_names, strict=True)):
        for method, curve in curves.items():
            fraction = np.linspace(0, 1, len(curve))
            style = {"linewidth": 2.4, "color": "black"} if method == "attention" else {"linewidth": 1.3}
            ax.plot(fraction, curve[:, k], label=f"{method} ({aucs[method][k]:.3f})", **style)
        ax.set_xlabel(f"fraction of pixels {'deleted' if mode == 'deletion' else 'inserted'}")
        ax.set_ylabel(score)
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, title="method (AUC)", title_fontsize=7)
    better = "lower" if mode == "deletion" else "higher"
    where = "to" if mode == "deletion" else "from"
    fig.suptitle(f"{mode.capitalize()} curves ({where} {substrate}), mean over states ({better} AUC is better)",
                 fontsize=10)  # fmt: skip
    _save(fig, filename)


def save_saliency_grid(filename: Path, images: np.ndarray, maps: dict[str, np.ndarray], actions: list[str],
                       input_type: str, outlines: np.ndarray | None = None) -> None:  # fmt: skip
    """One row per state: the input, then each method's map over it (each map scaled to its own max);
    ``outlines`` (N, H, W) bool, e.g. the decisive item, is drawn round on every panel."""
    rows, cols = len(images), 1 + len(maps)
    fig, axes = plt.subplots(rows, cols, figsize=(1.9 * cols, 1.9 * rows), dpi=120, squeeze=False)
    for r in range(rows):
        rgb = input_to_rgb(images[r], input_type)
        axes[r, 0].imshow(rgb)
        axes[r, 0].set_ylabel(actions[r], fontsize=8)
        for c, (method, method_maps) in enumerate(maps.items(), start=1):
            axes[r, c].imshow(overlay(rgb, method_maps[r], float(method_maps[r].max())))
            if r == 0:
                axes[r, c].set_title(method, fontsize=8)
        if outlines is not None:
            for ax in axes[r]:
                ax.contour(outlines[r].astype(float), levels=[0.5], colors="cyan", linewidths=0.9)
        axes[0, 0].set_title("input", fontsize=8)
        for ax in axes[r]:
            ax.set_xticks([])
            ax.set_yticks([])
    outlined = ", the decisive item outlined" if outlines is not None else ""
    fig.suptitle(f"Saliency maps of the DQN's chosen action (row label), per method{outlined}", fontsize=10)
    _save(fig, filename)


def save_sanity_maps(filename: Path, images: np.ndarray, pairs: dict[str, tuple[np.ndarray, np.ndarray]],
                     correlations: dict[str, float], input_type: str) -> None:  # fmt: skip
    """For each test, a column pair (original, randomised model) over the same states."""
    rows, cols = len(images), 1 + 2 * len(pairs)
    fig, axes = plt.subplots(rows, cols, figsize=(1.8 * cols, 1.8 * rows), dpi=120, squeeze=False)
    for r in range(rows):
        axes[r, 0].imshow(input_to_rgb(images[r], input_type))
        for c, (test, (original, randomised)) in enumerate(pairs.items()):
            for offset, maps in enumerate((original, randomised)):
                axes[r, 1 + 2 * c + offset].imshow(maps[r], cmap=CMAP)
                if r == 0:  # the test's name wrapped to the panel's width, so neighbouring titles do not collide
                    which = "original" if offset == 0 else f"randomised, rho={correlations[test]:.2f}"
                    axes[r, 1 + 2 * c + offset].set_title(f"{textwrap.fill(test, 24)}\n{which}", fontsize=7)
        for ax in axes[r]:
            ax.set_xticks([])
            ax.set_yticks([])
    fig.suptitle("Sanity check: maps of the trained model against a randomised one (Spearman rho)", fontsize=10,
                 y=1.0, va="bottom")  # above the panels' titles  # fmt: skip
    _save(fig, filename)
