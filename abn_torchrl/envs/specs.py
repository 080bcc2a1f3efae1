"""The observations of the home navigation task, described once for ``HomeNavEnv`` and ``HomeNavGymEnv``."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from abn_torchrl.envs.core import HomeNavConfig
from abn_torchrl.scene.layout import Layout


@dataclass(frozen=True)
class Field:
    """One observation entry: shape, numpy dtype and closed bounds (scalars, or one per element)."""

    shape: tuple[int, ...]
    dtype: type[np.generic]
    low: float | tuple[float, ...]
    high: float | tuple[float, ...]


def observation_fields(config: HomeNavConfig, layouts: Sequence[Layout]) -> dict[str, Field]:
    """The requested cameras, then the vectors and flags, in output order. The vectors are bounded
    by the rooms: the pose lies inside the largest room, distances are at most its diagonal."""
    size = config.image_size
    cameras = {
        "rgb": Field((size, size, 3), np.uint8, 0, 255),
        "depth": Field((1, size, size), np.float32, 0.0, config.camera.far),
        "semantic": Field((size, size), np.uint8, 0, 2),  # 0 floor, 1 wall, 2 furniture
    }
    size_x, size_y = (max(layout.size[axis] for layout in layouts) for axis in (0, 1))
    diagonal = math.hypot(size_x, size_y)
    flag = Field((1,), np.bool_, 0, 1)
    return {
        **{name: cameras[name] for name in config.sensors},
        **({"obstacle_scan": Field((config.obstacle_memory,), np.float32, 0.0, 1.0)} if config.obstacle_memory else {}),
        "subgoal": Field((2,), np.float32, (-math.pi, 0.0), (math.pi, diagonal)),  # angle, positive left; distance
        **(
            {"subgoal_ahead": Field((2 * ahead,), np.float32, (-math.pi, 0.0) * ahead, (math.pi, diagonal) * ahead)}
            if (ahead := config.subgoal_lookahead)
            else {}
        ),  # the next sub-goals' (angle, distance) pairs
        "pose": Field((3,), np.float32, (0.0, 0.0, -math.pi), (size_x, size_y, math.pi)),  # x, y, yaw
        "collision": flag,
        "success": flag,
        "goal_distance": Field((1,), np.float32, 0.0, diagonal),
    }
