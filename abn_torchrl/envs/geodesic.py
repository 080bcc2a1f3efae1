"""Geodesic distances on the true map (clutter included), for a progress reward that pays for the
detour round an obstacle instead of charging for it."""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

_NEIGHBOURS = ((0, 1), (1, 0), (1, 1), (1, -1))  # each undirected 8-neighbour edge once


class GeodesicDistance:
    """Shortest-path lengths for the robot's centre through the free cells of a grid.

    ``free`` (rows along ``ys``, columns along ``xs``, cell centres evenly spaced) marks where the
    robot's centre fits; neighbours (8-connected) are joined by their centre distance.
    :meth:`field` gives every cell's distance to a target disc, :meth:`at` reads one at a point.
    """

    def __init__(self, free: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> None:
        self.xs, self.ys, self.free = np.asarray(xs), np.asarray(ys), np.asarray(free, dtype=bool)
        self.resolution = float(self.xs[1] - self.xs[0])
        self.origin = np.array([self.xs[0], self.ys[0]]) - self.resolution / 2
        self.node = np.full(self.free.shape, -1)
        self.node[self.free] = np.arange(int(self.free.sum()))
        grid = np.stack(np.meshgrid(self.xs, self.ys, indexing="xy"), axis=-1)
        self.centres = grid[self.free]
        self.graph = self._graph()

    @classmethod
    def from_clearance(
        cls, values: np.ndarray, xs: np.ndarray, ys: np.ndarray, robot_radius: float, stride: int = 2
    ) -> GeodesicDistance:
        """From a clearance grid (a ``ClearanceMap``'s ``values``, ``xs``, ``ys``), every ``stride``-th
        cell: free where the clearance is at least ``robot_radius``."""
        return cls(values[::stride, ::stride] >= robot_radius, xs[::stride], ys[::stride])

    def _graph(self) -> coo_matrix:
        rows, cols, weights = [], [], []
        height, width = self.free.shape
        for dr, dc in _NEIGHBOURS:
            a = self.node[max(0, -dr) : height - max(0, dr), max(0, -dc) : width - max(0, dc)]
            b = self.node[max(0, dr) : height + min(0, dr) or None, max(0, dc) : width + min(0, dc) or None]
            joined = (a >= 0) & (b >= 0)
            rows.append(a[joined])
            cols.append(b[joined])
            weights.append(np.full(int(joined.sum()), self.resolution * math.hypot(dr, dc)))
        n = len(self.centres)
        return coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))

    def field(self, centre, radius: float) -> np.ndarray:
        """Per free cell, the geodesic distance to the disc (``centre``, ``radius``); a disc that holds
        no free cell is entered at its nearest free cell. Unreachable cells are inf."""
        offsets = np.linalg.norm(self.centres - np.asarray(centre, dtype=np.float64), axis=1)
        inside = np.flatnonzero(offsets <= radius)
        if len(inside):
            return dijkstra(self.graph, directed=False, indices=inside, min_only=True)
        nearest = int(np.argmin(offsets))
        return dijkstra(self.graph, directed=False, indices=nearest) + offsets[nearest] - radius

    def at(self, field: np.ndarray, point) -> float:
        """``field`` at ``point``: the best free cell of the 3 x 3 cells around it plus the way there (inf if
        none is free, or off the grid)."""
        return float(self.at_points(field, point)[0])

    def at_points(self, field: np.ndarray, points: np.ndarray) -> np.ndarray:
        """:meth:`at` of each of ``points`` (N, 2) at once."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        cells = np.floor((points - self.origin) / self.resolution).astype(int)[:, ::-1]  # (row, col)
        offsets = np.array([(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1)])
        rows, cols = (cells[:, None, :] + offsets[None]).transpose(2, 0, 1)  # (N, 9) each
        height, width = self.node.shape
        inside = (rows >= 0) & (rows < height) & (cols >= 0) & (cols < width)
        node = np.where(inside, self.node[rows.clip(0, height - 1), cols.clip(0, width - 1)], -1)
        way = np.linalg.norm(self.centres[node] - points[:, None, :], axis=-1)
        return np.where(node >= 0, field[node] + way, np.inf).min(axis=1)
