"""ObstacleMemory: what the camera has seen of obstacles this episode, read out as a range scan around the robot."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

# a map footprint marks the cells whose centres lie within this many cells of it: every cell it shares an edge
# with (0.5), with room for rounding, and no cell that only meets it at a corner (0.71)
MAP_TOUCH_CELLS = 0.6


class ObstacleMemory:
    """A top-down grid of the obstacle points that the camera's earlier views hit, read out as a
    remembered range scan around the robot (the local map of map-based navigation agents, e.g. Active
    Neural SLAM, kept to one number per bearing so that it joins the sub-goal vector).

    A point is an obstacle when it lies between ``min_height`` and ``max_height`` above the floor (the floor
    itself and anything above the robot do not block it). :meth:`scan` gives, per bearing bin, the
    nearness ``1 - d / range_m`` of the nearest remembered cell within ``range_m`` (0: nothing seen there).
    Bin ``k`` covers the bearings ``[-pi + k * w, -pi + (k + 1) * w)`` relative to the heading, positive
    left (``w = 2 pi / bins``): the first bin lies behind the robot, the middle ones ahead.

    Args:
        bins: bearing bins of the scan.
        range_m: the farthest remembered cell that counts.
        cell_m: side of a grid cell.
        min_height, max_height: the heights (m above the floor) of points that are obstacles.
    """

    def __init__(
        self, bins: int, range_m: float, cell_m: float = 0.05, min_height: float = 0.03, max_height: float = 1.0
    ) -> None:
        if not (isinstance(bins, int) and bins > 0):
            raise ValueError(f"bins must be a positive integer, got {bins!r}")
        if not range_m > 0:
            raise ValueError(f"range_m must be positive, got {range_m!r}")
        self.bins, self.range_m, self.cell_m = bins, float(range_m), float(cell_m)
        self.min_height, self.max_height = min_height, max_height
        self.grid = np.zeros((1, 1), dtype=bool)

    def reset(self, size_xy: tuple[float, float]) -> None:
        """Forget everything: a new episode in a home of ``size_xy`` metres."""
        self.grid = np.zeros([math.ceil(side / self.cell_m) + 1 for side in size_xy], dtype=bool)

    def add_map(self, clearance: Callable[[np.ndarray], np.ndarray]) -> None:
        """Remember every cell that a footprint of the map (walls and mapped furniture) touches: its centre lies
        within 0.6 cells of one (``clearance`` gives the exact distance of points (N, 2) to the footprints, e.g.
        ``World.clearance``). What the robot knows of its home before it looks; the room's own walls lie outside
        the grid, so along them this marks the row of cells their inner faces border."""
        cells = np.stack(np.meshgrid(*map(np.arange, self.grid.shape), indexing="ij"), axis=-1).reshape(-1, 2)
        near = clearance((cells + 0.5) * self.cell_m) < MAP_TOUCH_CELLS * self.cell_m
        self.grid |= near.reshape(self.grid.shape)

    def add(self, points: np.ndarray) -> None:
        """Remember the obstacle points among world-frame ``points`` (N, 3)."""
        height = points[:, 2]
        obstacle = points[(height > self.min_height) & (height < self.max_height), :2]
        cells = np.floor(obstacle / self.cell_m).astype(np.int64)
        inside = ((cells >= 0) & (cells < self.grid.shape)).all(axis=1)
        self.grid[cells[inside, 0], cells[inside, 1]] = True

    def scan(self, pose: tuple[float, float, float]) -> np.ndarray:
        """The remembered nearness per bearing bin (float32, (bins,)) from robot ``pose`` (x, y, yaw)."""
        x, y, yaw = pose
        reach = math.ceil(self.range_m / self.cell_m) + 1
        ix, iy = math.floor(x / self.cell_m), math.floor(y / self.cell_m)
        x0, y0 = max(ix - reach, 0), max(iy - reach, 0)
        cx, cy = np.nonzero(self.grid[x0 : ix + reach + 1, y0 : iy + reach + 1])
        dx = (cx + x0 + 0.5) * self.cell_m - x
        dy = (cy + y0 + 0.5) * self.cell_m - y
        distance = np.hypot(dx, dy)
        near = distance < self.range_m
        bearing = np.remainder(np.arctan2(dy[near], dx[near]) - yaw + math.pi, 2 * math.pi)
        index = np.minimum((bearing * (self.bins / (2 * math.pi))).astype(np.int64), self.bins - 1)
        nearest = np.full(self.bins, self.range_m)
        np.minimum.at(nearest, index, distance[near])
        return (1.0 - nearest / self.range_m).astype(np.float32)
