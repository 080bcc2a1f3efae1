"""The paper's attention figures as numbers: Fig. 4's left / middle / right attention mass per action (also
split by the side of the image the obstacle is on), and Fig. 5's sub-goal sweep as map differences.

Sides are image thirds. The obstacle's side is the third holding the centroid of, on ground-truth states,
the decisive clutter item (:mod:`~abn_torchrl.explain.ground_truth`); on other states, the nearest obstacle
pixels: for semantic input the lowest image row of wall or furniture (with the camera pitched down, lower
rows are nearer on the floor), for depth input the nearest tenth of a metre.
"""

from __future__ import annotations

import math

import numpy as np
import torch
from tensordict import TensorDict

from abn_torchrl.envs.core import ACTION_NAMES
from abn_torchrl.explain.figures import thirds_mass
from abn_torchrl.modules import ExplainedQNetwork
from abn_torchrl.transforms import SubgoalEncoding, newest_frame
from abn_torchrl.transforms.segmentation import class_image

SIDES = ("left", "middle", "right")
SWEEP_ANGLES = {"0": 0.0, "+pi/4": math.pi / 4, "-pi/4": -math.pi / 4}


def side_of(masks: np.ndarray) -> np.ndarray:
    """The third (0 left, 1 middle, 2 right) of each mask's (N, H, W) column centroid; -1 for an empty mask."""
    w = masks.shape[-1]
    columns = masks.sum(-2)
    total = columns.sum(-1)
    centroid = (columns * np.arange(w)).sum(-1) / np.maximum(total, 1)
    return np.where(total > 0, np.minimum((3 * (centroid + 0.5) / w).astype(int), 2), -1)


def nearest_obstacle_masks(images: np.ndarray, env_cfg: dict) -> np.ndarray | None:
    """The nearest obstacle pixels of each image (N, H, W) bool, or None when the input cannot say (rgb, blind).

    Semantic: the wall and furniture pixels of the lowest image row that has any. Depth: pixels within
    0.1 m of the image's nearest depth. Of a frame stack, the newest frame's.
    """
    input_type = env_cfg.get("input", "semantic")
    images = newest_frame(images, input_type)
    if input_type == "depth":
        depth = images[:, 0] * env_cfg.get("max_depth", 5.0)
        return depth <= depth.reshape(len(depth), -1).min(1)[:, None, None] + 0.1
    if input_type != "semantic":
        return None
    floor = class_image("floor", (1, 1), env_cfg.get("semantic_encoding", "onehot")).numpy()
    obstacle = np.abs(images - floor).sum(1) > 1e-6
    rows = obstacle.any(-1)
    height = rows.shape[-1]
    lowest = np.where(rows.any(-1), height - 1 - np.argmax(rows[:, ::-1], -1), -1)
    masks = np.zeros_like(obstacle)
    hit = np.nonzero(lowest >= 0)[0]
    masks[hit, lowest[hit]] = obstacle[hit, lowest[hit]]
    return masks


def thirds_by_action(maps: np.ndarray, actions: np.ndarray, sides: np.ndarray | None = None) -> dict:
    """Fig. 4 as numbers: per action (and, given ``sides``, per obstacle side) the state count and the
    mean left / middle / right share of attention mass."""

    def shares(chosen: np.ndarray) -> dict:
        out = {"count": int(chosen.sum())}
        if chosen.any():
            out.update(zip(SIDES, (float(x) for x in thirds_mass(maps[chosen]).mean(0)), strict=True))
        return out

    table = {name: shares(actions == a) for a, name in enumerate(ACTION_NAMES)}
    if sides is not None:
        for a, name in enumerate(ACTION_NAMES):
            table[name]["by_obstacle_side"] = {
                side: shares((actions == a) & (sides == s)) for s, side in enumerate(SIDES)
            }
    return table


@torch.no_grad()
def sweep_maps(model: ExplainedQNetwork, images: torch.Tensor, subgoals: torch.Tensor, distance_m: float,
               max_distance: float = 2.0) -> tuple[dict[str, torch.Tensor], dict[str, torch.Tensor]]:  # fmt: skip
    """The attention maps and greedy actions of the same images with the sub-goal at each of
    :data:`SWEEP_ANGLES`, ``distance_m`` away (the rest of the sub-goal vector, e.g. the previous
    action, kept): the paper's Fig. 5."""
    encode = SubgoalEncoding(max_distance)
    maps, actions = {}, {}
    for label, angle in SWEEP_ANGLES.items():
        raw = torch.tensor([angle, distance_m]).expand(len(images), 2)
        encoded = encode(TensorDict({"subgoal": raw}, [len(images)]))["subgoal_features"]
        _, actions[label], *_, maps[label] = model(images, torch.cat([encoded, subgoals[:, 2:]], dim=-1))
    return maps, actions


def subgoal_sweep(model: ExplainedQNetwork, images: torch.Tensor, subgoals: torch.Tensor, distance_m: float,
                  max_distance: float = 2.0) -> dict:  # fmt: skip
    """Fig. 5 as numbers (:func:`sweep_maps`). Per angle against 0: the mean absolute map difference
    relative to the mean map value at angle 0, the change of the left- and right-third mass shares,
    and how often the greedy action differs."""
    maps, actions = sweep_maps(model, images, subgoals, distance_m, max_distance)
    maps = {label: m.numpy() for label, m in maps.items()}
    reference, scale = maps["0"], float(np.abs(maps["0"]).mean()) or 1.0
    thirds = {label: thirds_mass(m).mean(0) for label, m in maps.items()}
    return {label: {"relative_mean_abs_difference": float(np.abs(maps[label] - reference).mean() / scale),
                    "left_share_change": float(thirds[label][0] - thirds["0"][0]),
                    "right_share_change": float(thirds[label][2] - thirds["0"][2]),
                    "action_changed": float((actions[label] != actions["0"]).float().mean())}
            for label in SWEEP_ANGLES if label != "0"}  # fmt: skip
