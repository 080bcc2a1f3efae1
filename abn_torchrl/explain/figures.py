"""Attention-map figures: per-action averages (paper Fig. 4), sub-goal sweeps (Fig. 5), rollout GIFs (Fig. 7).

Each function takes arrays and writes a picture; none reaches into training state.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import imageio.v2 as imageio
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from abn_torchrl.atomic import save_figure, write_atomic  # noqa: E402
from abn_torchrl.envs.core import ACTION_NAMES  # noqa: E402
from abn_torchrl.scene.layout import Layout  # noqa: E402
from abn_torchrl.scene.renderer import SEMANTIC_PALETTE  # noqa: E402
from abn_torchrl.scene.topdown import draw_layout  # noqa: E402
from abn_torchrl.transforms import newest_frame  # noqa: E402

CMAP = "inferno"


def input_to_rgb(image: np.ndarray, input_type: str) -> np.ndarray:
    """The network image (C, H, W) in [0, 1] as RGB float (H, W, 3): one-hot (or averaged one-hot)
    semantics mixed from the class palette, depth as grey, rgb as is; of a frame stack, the newest frame."""
    image = newest_frame(image, input_type)
    if input_type == "semantic":
        return np.einsum("chw,cd->hwd", image, SEMANTIC_PALETTE / 255.0).clip(0, 1)
    if input_type == "depth":
        return np.repeat(image[0][..., None], 3, axis=-1)
    return np.moveaxis(image, 0, -1)


def overlay(rgb: np.ndarray, attention: np.ndarray, vmax: float, alpha: float = 0.55) -> np.ndarray:
    """``attention`` (H, W) coloured with the shared scale [0, vmax] over ``rgb`` (H, W, 3)."""
    heat = plt.get_cmap(CMAP)(np.clip(attention / max(vmax, 1e-12), 0, 1))[..., :3]
    return (1 - alpha) * rgb + alpha * heat


def thirds_mass(maps: np.ndarray) -> np.ndarray:
    """Share of attention mass in the left, middle and right thirds of each map (N, H, W) -> (N, 3)."""
    w = maps.shape[-1]
    cuts = [0, w // 3, w - w // 3, w]
    mass = np.stack([maps[..., a:b].sum(axis=(-2, -1)) for a, b in zip(cuts[:-1], cuts[1:], strict=True)], -1)
    return mass / np.maximum(mass.sum(-1, keepdims=True), 1e-12)


def save_per_action_average(
    filename: Path, images: np.ndarray, maps: np.ndarray, actions: np.ndarray, input_type: str
) -> dict:
    """Averaged input image and averaged attention map per selected action (paper Fig. 4), one
    colour scale for all maps; returns per action the count and the left/middle/right mass shares."""
    stats, mean_maps = {}, {}
    for a, name in enumerate(ACTION_NAMES):
        chosen = actions == a
        stats[name] = {"count": int(chosen.sum())}
        if chosen.any():
            mean_maps[name] = (images[chosen].mean(0), maps[chosen].mean(0))
            left, middle, right = thirds_mass(maps[chosen]).mean(0)
            stats[name].update(left_third=float(left), middle_third=float(middle), right_third=float(right))
    vmax = max((m.max() for _, m in mean_maps.values()), default=1.0)
    fig, axes = plt.subplots(2, len(ACTION_NAMES), figsize=(3.2 * len(ACTION_NAMES), 6.4), dpi=120, squeeze=False)
    for c, name in enumerate(ACTION_NAMES):
        for r in range(2):
            axes[r, c].set_xticks([])
            axes[r, c].set_yticks([])
        if name not in mean_maps:
            axes[0, c].set_title(f"{name} (never chosen)", fontsize=9)
            continue
        image, attention = mean_maps[name]
        axes[0, c].imshow(input_to_rgb(image, input_type))
        axes[0, c].set_title(f"{name}: mean input (n={stats[name]['count']})", fontsize=9)
        shown = axes[1, c].imshow(attention, cmap=CMAP, vmin=0, vmax=vmax)
        s = stats[name]
        axes[1, c].set_title(
            f"mean attention  L {s['left_third']:.2f} / M {s['middle_third']:.2f} / R {s['right_third']:.2f}",
            fontsize=8,
        )
    fig.colorbar(shown, ax=axes[1, :].tolist(), fraction=0.025, label="attention (shared scale)")
    fig.suptitle("Averaged inputs and attention maps per selected action", fontsize=10)
    save_figure(fig, filename, bbox_inches="tight")
    plt.close(fig)
    return stats


def save_subgoal_sweep(
    filename: Path, images: np.ndarray, sweeps: np.ndarray, labels: list[str], actions: np.ndarray, input_type: str
) -> None:
    """Rows: one image each; columns: the input, then the attention map for each sub-goal in
    ``labels`` (paper Fig. 5); ``sweeps`` (N, len(labels), H, W), ``actions`` (N, len(labels))."""
    vmax = float(sweeps.max())
    n, k = sweeps.shape[:2]
    fig, axes = plt.subplots(n, k + 1, figsize=(2.3 * (k + 1), 2.3 * n), dpi=110, squeeze=False)
    for i in range(n):
        rgb = input_to_rgb(images[i], input_type)
        axes[i, 0].imshow(rgb)
        for j in range(k):
            shown = axes[i, j + 1].imshow(sweeps[i, j], cmap=CMAP, vmin=0, vmax=vmax)
            axes[i, j + 1].set_xlabel(f"DQN: {ACTION_NAMES[actions[i, j]]}", fontsize=7)
        for ax in axes[i]:
            ax.set_xticks([])
            ax.set_yticks([])
    axes[0, 0].set_title("input", fontsize=8)
    for j, label in enumerate(labels):
        axes[0, j + 1].set_title(label, fontsize=8)
    fig.colorbar(shown, ax=axes.ravel().tolist(), fraction=0.02, label="attention (shared scale)")
    save_figure(fig, filename, bbox_inches="tight")
    plt.close(fig)


def episode_overlay(episode) -> dict:
    """What ``save_rollout_gif`` draws of an ``envs.episodes.Episode`` over the home: start, goal, path, sub-goals
    and the walkers' ways."""
    return {"start": episode.start, "goal": episode.goal, "path": episode.path, "subgoals": episode.subgoals,
            "walks": episode.walks}  # fmt: skip


def save_rollout_gif(
    filename: Path,
    layouts: Sequence[Layout],
    poses: np.ndarray,
    images: np.ndarray,
    maps: np.ndarray,
    actions: np.ndarray,
    input_type: str,
    episode: dict,
    fps: int = 4,
    camera: np.ndarray | None = None,
) -> Path:
    """Frame by frame (paper Fig. 7): top-down trajectory so far in the home as that step found it
    (``layouts[t]``: walkers where they were; ``episode["walks"]``, if given, their ways), the input image, the
    attention overlay (one colour scale for the whole rollout). Given ``camera`` (T, H, W, 3) uint8, it comes
    before the input, which is then labelled as what the DQN reads (e.g. the SegNet's output in the real proxy)."""
    vmax = float(maps.max())
    panels = 3 if camera is None else 4
    frames = []
    for t in range(len(images)):
        fig, axes = plt.subplots(1, panels, figsize=(10 if camera is None else 12.5, 3.6), dpi=80,
                                 gridspec_kw={"width_ratios": [1.3] + [1] * (panels - 1)})  # fmt: skip
        draw_layout(axes[0], layouts[t], start=episode["start"], goal=episode["goal"], path=episode["path"],
                    subgoals=episode["subgoals"], trajectory=poses[: t + 1, :2],
                    walks=episode.get("walks"))  # fmt: skip
        axes[0].get_legend().remove()
        if camera is not None:
            axes[1].imshow(camera[t])
            axes[1].set_title(f"camera, step {t}", fontsize=9)
        rgb = input_to_rgb(images[t], input_type)
        axes[-2].imshow(rgb)
        axes[-2].set_title(f"input, step {t}" if camera is None else f"{input_type} -> DQN input", fontsize=9)
        axes[-1].imshow(overlay(rgb, maps[t], vmax))
        axes[-1].set_title(f"attention, action: {ACTION_NAMES[actions[t]]}", fontsize=9)
        for ax in axes[1:]:
            ax.set_xticks([])
            ax.set_yticks([])
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png")
        plt.close(fig)
        frames.append(imageio.imread(buffer.getvalue()))
    return write_atomic(filename, lambda f: imageio.mimsave(f, frames, format="GIF", duration=1000 / fps, loop=0))
