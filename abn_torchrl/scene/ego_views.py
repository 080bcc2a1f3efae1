"""Ego-view figures: colourised depth and semantic images and labelled strips of frames."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from abn_torchrl.atomic import save_figure  # noqa: E402
from abn_torchrl.scene.renderer import SEMANTIC_CLASSES, SEMANTIC_PALETTE  # noqa: E402


def colorize_semantic(semantic: np.ndarray) -> np.ndarray:
    """Class ids (H, W) -> RGB uint8 (H, W, 3): floor sand, wall blue, furniture red."""
    return SEMANTIC_PALETTE[semantic]


def colorize_depth(depth: np.ndarray, max_depth: float = 6.0) -> np.ndarray:
    """Depth (1, H, W) or (H, W) metres -> RGB uint8 with the viridis map (near dark, far bright)."""
    depth = np.asarray(depth).reshape(depth.shape[-2:])
    return (plt.get_cmap("viridis")(np.clip(depth / max_depth, 0, 1))[..., :3] * 255).astype(np.uint8)


def save_ego_strip(
    filename: str | Path, rows: dict[str, list[np.ndarray]], column_titles: list[str] | None = None
) -> Path:
    """Write a grid of RGB frames, one labelled row per entry of ``rows`` (all rows equally long)."""
    n_cols = max(len(frames) for frames in rows.values())
    fig, axes = plt.subplots(len(rows), n_cols, figsize=(1.6 * n_cols + 0.8, 1.6 * len(rows)), dpi=120, squeeze=False)
    for r, (label, frames) in enumerate(rows.items()):
        for c in range(n_cols):
            ax = axes[r, c]
            ax.set_xticks([])
            ax.set_yticks([])
            if c < len(frames):
                ax.imshow(frames[c], interpolation="nearest")
            if c == 0:
                ax.set_ylabel(label, fontsize=8)
            if r == 0 and column_titles:
                ax.set_title(column_titles[c], fontsize=7)
    handles = [plt.Rectangle((0, 0), 1, 1, color=SEMANTIC_PALETTE[i] / 255) for i in range(len(SEMANTIC_CLASSES))]
    fig.legend(handles, SEMANTIC_CLASSES, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    save_figure(fig, filename)
    plt.close(fig)
    return Path(filename)
