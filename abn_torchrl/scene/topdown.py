"""Top-down maps of a layout, optionally with start, goal, RRT* path, sub-goals and trajectory.

matplotlib is imported by the functions that draw, not with the module: every collector worker imports
this module (through :mod:`abn_torchrl.scene`), and matplotlib would add about 0.5 s to each start
(``benchmarks/process_start.py``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from abn_torchrl.atomic import save_figure
from abn_torchrl.scene.geometry import rect_corners
from abn_torchrl.scene.layout import Layout, items_footprints

if TYPE_CHECKING:
    from matplotlib.axes import Axes

WALL_COLOR, FURNITURE_COLOR, FLOOR_COLOR, CLUTTER_COLOR = "#4a4a5a", "#c8553d", "#f3ead8", "#7b3fa0"


def draw_layout(
    ax: Axes,
    layout: Layout,
    robot_height: float = 1.0,
    start: tuple[float, ...] | None = None,
    goal: tuple[float, float] | None = None,
    path: np.ndarray | None = None,
    subgoals: np.ndarray | None = None,
    trajectory: np.ndarray | None = None,
    robot_radius: float = 0.22,
    walks: list[tuple[tuple[float, float], tuple[float, float]]] | None = None,
) -> None:
    """Draw the collision footprints of ``layout`` (what the robot can bump into: walls, mapped
    furniture, and hatched in purple the unmapped clutter, walkers included) and the overlays; ``walks``
    are the walkers' ways (a, b), drawn as dashed purple lines."""
    from matplotlib.patches import Circle, Polygon

    t = layout.wall_thickness
    ax.add_patch(Polygon([(0, 0), (layout.size[0], 0), layout.size, (0, layout.size[1])], color=FLOOR_COLOR, zorder=0))
    walls = [box.rect for box in layout.wall_boxes() if box.z0 < robot_height]
    for rect in walls:
        ax.add_patch(Polygon(rect_corners(*rect), closed=True, color=WALL_COLOR))
    for items, color, hatch in ((layout.furniture, FURNITURE_COLOR, None), (layout.clutter, CLUTTER_COLOR, "////")):
        footprints = items_footprints(items, robot_height)
        for rect in footprints.rects:
            ax.add_patch(Polygon(rect_corners(*rect), closed=True, fc=color, ec=color, alpha=0.8, hatch=hatch, lw=0.5))
        for cx, cy, r in footprints.circles:
            ax.add_patch(Circle((cx, cy), r, fc=color, ec=color, alpha=0.8, hatch=hatch, lw=0.5))
    for item in layout.furniture + layout.clutter:
        ax.text(*item.position, item.kind.replace("_", " "), fontsize=5, ha="center", va="center", color="#222")
    for i, (a, b) in enumerate(walks or ()):
        ax.plot([a[0], b[0]], [a[1], b[1]], "--", color=CLUTTER_COLOR, lw=1.2, label=None if i else "walker's way",
                zorder=3)  # fmt: skip
    if path is not None:
        ax.plot(path[:, 0], path[:, 1], "-", color="#2a6fdb", lw=1.2, label="RRT* path", zorder=3)
    if subgoals is not None:
        ax.plot(
            subgoals[:, 0], subgoals[:, 1], "o", color="#f2a93b", ms=4, mec="k", mew=0.4, label="sub-goals", zorder=4
        )
    if trajectory is not None:
        ax.plot(trajectory[:, 0], trajectory[:, 1], "-", color="#111", lw=1.0, label="trajectory", zorder=5)
    if start is not None:
        ax.add_patch(Circle(start[:2], robot_radius, fill=False, color="#1b9e3e", lw=1.2, zorder=6))
        if len(start) > 2:
            dx, dy = 0.35 * math.cos(start[2]), 0.35 * math.sin(start[2])
            ax.arrow(start[0], start[1], dx, dy, width=0.02, color="#1b9e3e", zorder=6)
        ax.plot(*start[:2], "o", color="#1b9e3e", ms=3, label="start", zorder=6)
    if goal is not None:
        ax.plot(*goal, "*", color="#d62728", ms=11, mec="k", mew=0.5, label="goal", zorder=6)
    ax.set_xlim(-t - 0.1, layout.size[0] + t + 0.1)
    ax.set_ylim(-t - 0.1, layout.size[1] + t + 0.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(layout.name)
    if any(v is not None for v in (path, subgoals, trajectory, start, goal)) or walks:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)


def save_topdown(filename: str | Path, layout: Layout, **overlays) -> Path:
    """Write a top-down PNG of ``layout`` with optional overlays (see :func:`draw_layout`)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.4, 6 * layout.size[1] / layout.size[0] + 0.4), dpi=130)
    draw_layout(fig.subplots(), layout, **overlays)
    fig.tight_layout()
    save_figure(fig, filename)
    return Path(filename)
