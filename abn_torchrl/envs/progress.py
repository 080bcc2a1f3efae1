"""Sub-goal tracking by progress along the planned path, so a detour does not trap the agent."""

from __future__ import annotations

import math

import numpy as np


class PathProgress:
    """The robot's progress along a path and the current sub-goal (docs/env.md, "Sub-goal tracking").

    Progress is the arc length of the robot's projection onto the path, searched from the current
    progress up to ``window_m`` ahead and counted only while the robot is within ``track_radius_m``
    of the path (0: progress is not tracked); it never decreases. A sub-goal is passed when the robot comes within
    ``subgoal_radius_m`` of it (plus its ``reach``: how far away the nearest point is where the
    robot fits, for a sub-goal that clutter covers), or when progress reaches the sub-goal's own
    arc length, which is how a sub-goal behind an unmapped obstacle is passed by driving round it.
    The last sub-goal (the goal) is only ever reached by the goal radius, which the env checks.

    Args:
        path: (N, 2) polyline from the start to the goal.
        subgoals: (M, 2) points on ``path`` in order, the last one its end.
        reach: (M,) extra radius per sub-goal (default 0).
    """

    def __init__(
        self,
        path: np.ndarray,
        subgoals: np.ndarray,
        subgoal_radius_m: float,
        track_radius_m: float,
        window_m: float,
        reach: np.ndarray | None = None,
    ) -> None:
        self.starts = np.asarray(path[:-1], dtype=np.float64)
        self.deltas = np.diff(np.asarray(path, dtype=np.float64), axis=0)
        self.lengths = np.linalg.norm(self.deltas, axis=1)
        self.offsets = np.concatenate([[0.0], np.cumsum(self.lengths)[:-1]])
        self.subgoals = np.asarray(subgoals, dtype=np.float64)
        arcs = [0.0]
        for point in self.subgoals:  # in order along the path, so a path passing near itself is no trap
            arcs.append(self.project(point, arcs[-1], math.inf)[0])
        self.subgoal_arcs = np.array(arcs[1:])
        self.radii = subgoal_radius_m + (np.zeros(len(self.subgoals)) if reach is None else np.asarray(reach))
        self.track_radius = track_radius_m
        self.window = window_m
        self.progress = 0.0
        self.index = 0

    def project(self, point: np.ndarray, low: float, high: float) -> tuple[float, float]:
        """(arc length, distance) of the point of the path between arc lengths ``low`` and ``high``
        nearest to ``point``."""
        ends = self.offsets + self.lengths
        keep = (ends >= low) & (self.offsets <= high) & (self.lengths > 0)
        starts, deltas, lengths, offsets = self.starts[keep], self.deltas[keep], self.lengths[keep], self.offsets[keep]
        t = np.einsum("ij,ij->i", np.asarray(point) - starts, deltas) / lengths**2
        t_low = np.clip((low - offsets) / lengths, 0.0, 1.0)
        t_high = np.clip((high - offsets) / lengths, 0.0, 1.0)
        t = np.clip(t, t_low, t_high)
        distances = np.linalg.norm(starts + t[:, None] * deltas - point, axis=1)
        best = int(np.argmin(distances))
        return float(offsets[best] + t[best] * lengths[best]), float(distances[best])

    def update(self, position: np.ndarray) -> int:
        """Advance progress and the sub-goal for the robot at ``position``; returns how many
        sub-goals were passed."""
        if self.track_radius > 0:
            arc, distance = self.project(position, self.progress, self.progress + self.window)
            if distance <= self.track_radius:
                self.progress = max(self.progress, arc)
        passed, last = 0, len(self.subgoals) - 1
        while self.index < last and (
            self.progress >= self.subgoal_arcs[self.index]
            or math.dist(position, self.subgoals[self.index]) < self.radii[self.index]
        ):
            self.progress = max(self.progress, float(self.subgoal_arcs[self.index]))
            self.index += 1
            passed += 1
        return passed

    @property
    def subgoal(self) -> np.ndarray:
        return self.subgoals[self.index]
