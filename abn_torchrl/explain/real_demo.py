"""The real-proxy demo figure (paper Fig. 7): camera RGB, the SegNet's output the DQN reads, the attention map."""

from __future__ import annotations

import io
from pathlib import Path

import imageio.v2 as imageio
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from abn_torchrl.envs.home_nav import ACTION_NAMES  # noqa: E402
from abn_torchrl.explain.figures import input_to_rgb, overlay  # noqa: E402
from abn_torchrl.scene.layout import Layout  # noqa: E402
from abn_torchrl.scene.topdown import draw_layout  # noqa: E402


def save_real_rollout_gif(
    filename: Path,
    layout: Layout,
    poses: np.ndarray,
    rgb: np.ndarray,
    images: np.ndarray,
    maps: np.ndarray,
    actions: np.ndarray,
    episode: dict,
    fps: int = 4,
) -> Path:
    """Frame by frame: top-down trajectory so far, the camera ``rgb`` (T, H, W, 3) uint8, the
    SegNet's one-hot ``images`` (T, 3, H, W) fed to the DQN, and the attention ``maps`` (T, H, W)
    over it (one colour scale for the whole rollout)."""
    vmax = float(maps.max())
    frames = []
    for t in range(len(images)):
        fig, axes = plt.subplots(1, 4, figsize=(12.5, 3.6), dpi=80, gridspec_kw={"width_ratios": [1.3, 1, 1, 1]})
        draw_layout(axes[0], layout, start=episode["start"], goal=episode["goal"], path=episode["path"],
                    subgoals=episode["subgoals"], trajectory=poses[: t + 1, :2])  # fmt: skip
        axes[0].get_legend().remove()
        segmentation = input_to_rgb(images[t], "semantic")
        axes[1].imshow(rgb[t])
        axes[1].set_title(f"real-proxy camera, step {t}", fontsize=9)
        axes[2].imshow(segmentation)
        axes[2].set_title("SegNet -> DQN input", fontsize=9)
        axes[3].imshow(overlay(segmentation, maps[t], vmax))
        axes[3].set_title(f"attention, action: {ACTION_NAMES[actions[t]]}", fontsize=9)
        for ax in axes[1:]:
            ax.set_xticks([])
            ax.set_yticks([])
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png")
        plt.close(fig)
        frames.append(imageio.imread(buffer.getvalue()))
    filename.parent.mkdir(parents=True, exist_ok=True)
    imageio.mimsave(filename, frames, duration=1000 / fps, loop=0)
    return filename
