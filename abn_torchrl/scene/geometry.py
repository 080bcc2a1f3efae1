"""2-D obstacle footprints and clearance: the one geometry for collisions, planning and maps."""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Footprints:
    """Obstacle footprints on the floor plane.

    Attributes:
        rects: (R, 5) oriented rectangles ``(cx, cy, half_x, half_y, yaw)``.
        circles: (C, 3) discs ``(cx, cy, radius)``.
    """

    rects: np.ndarray
    circles: np.ndarray

    def clearance(self, points: np.ndarray) -> np.ndarray:
        """Exact Euclidean distance from each point (P, 2) to the nearest footprint (0 inside one)."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        best = np.full(len(points), np.inf)
        if len(self.rects):
            cx, cy, hx, hy, yaw = self.rects.T
            dx = points[:, None, 0] - cx
            dy = points[:, None, 1] - cy
            cos, sin = np.cos(yaw), np.sin(yaw)
            local_x = np.abs(cos * dx + sin * dy) - hx
            local_y = np.abs(-sin * dx + cos * dy) - hy
            dist = np.hypot(np.maximum(local_x, 0.0), np.maximum(local_y, 0.0))
            best = np.minimum(best, dist.min(axis=1))
        if len(self.circles):
            cx, cy, r = self.circles.T
            dist = np.hypot(points[:, None, 0] - cx, points[:, None, 1] - cy) - r
            best = np.minimum(best, np.maximum(dist, 0.0).min(axis=1))
        return best


def rect_corners(cx: float, cy: float, hx: float, hy: float, yaw: float) -> np.ndarray:
    """The four corners (4, 2) of an oriented rectangle."""
    cos, sin = np.cos(yaw), np.sin(yaw)
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    return local @ np.array([[cos, sin], [-sin, cos]]) + np.array([cx, cy])


def rects_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two oriented rectangles ``(cx, cy, hx, hy, yaw)`` overlap (separating-axis test)."""
    if math.hypot(a[0] - b[0], a[1] - b[1]) >= math.hypot(a[2], a[3]) + math.hypot(b[2], b[3]):
        return False  # their circumcircles are apart: most pairs end here
    corners_a, corners_b = rect_corners(*a), rect_corners(*b)
    for yaw in (a[4], b[4]):
        for axis in (np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])):
            pa, pb = corners_a @ axis, corners_b @ axis
            if pa.max() <= pb.min() or pb.max() <= pa.min():
                return False
    return True


class ClearanceMap:
    """Clearance sampled on a grid over the room, for fast planning checks and drawing.

    Each cell holds the exact clearance of its centre, so ``clearance_at`` is within half a cell
    diagonal of the true value; planners add a margin larger than that.
    """

    def __init__(
        self,
        footprints: Footprints,
        bounds: tuple[float, float, float, float],
        resolution: float = 0.025,
    ) -> None:
        self.bounds = bounds
        self.resolution = resolution
        xmin, xmax, ymin, ymax = bounds
        self.xs = np.arange(xmin + resolution / 2, xmax, resolution)
        self.ys = np.arange(ymin + resolution / 2, ymax, resolution)
        grid_x, grid_y = np.meshgrid(self.xs, self.ys, indexing="xy")
        points = np.stack([grid_x.ravel(), grid_y.ravel()], axis=1)
        values = np.concatenate(
            [footprints.clearance(chunk) for chunk in np.array_split(points, max(1, len(points) // 8192))]
        )
        self.values = values.reshape(len(self.ys), len(self.xs))

    def with_values(self, values: np.ndarray) -> ClearanceMap:
        """The same grid holding ``values`` (e.g. this one's with obstacles added)."""
        if values.shape != self.values.shape:
            raise ValueError(f"values must have the grid's shape {self.values.shape}, got {values.shape}")
        grid = copy.copy(self)
        grid.values = values
        return grid

    def cells(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The grid cell (row, column) holding each of ``points`` (N, 2), and whether it lies on the grid."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        cols = np.floor((points[:, 0] - self.bounds[0]) / self.resolution).astype(np.int64)
        rows = np.floor((points[:, 1] - self.bounds[2]) / self.resolution).astype(np.int64)
        inside = (rows >= 0) & (rows < self.values.shape[0]) & (cols >= 0) & (cols < self.values.shape[1])
        return rows, cols, inside

    def clearance_at_points(self, points: np.ndarray) -> np.ndarray:
        """:meth:`clearance_at` of each of ``points`` (N, 2) at once."""
        rows, cols, inside = self.cells(points)
        out = np.zeros(len(rows))
        out[inside] = self.values[rows[inside], cols[inside]]
        return out

    def clearance_at(self, x: float, y: float) -> float:
        """Clearance of the grid cell containing (x, y); 0 outside the bounds."""
        col = math.floor((x - self.bounds[0]) / self.resolution)
        row = math.floor((y - self.bounds[2]) / self.resolution)
        if 0 <= row < self.values.shape[0] and 0 <= col < self.values.shape[1]:
            return float(self.values[row, col])
        return 0.0
