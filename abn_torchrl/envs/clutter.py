"""Unmapped obstacles: per-episode clutter on and beside the planned path, which only the camera sees."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from abn_torchrl.scene.clutter import CLUTTER_KINDS
from abn_torchrl.scene.geometry import ClearanceMap, Footprints, rects_overlap
from abn_torchrl.scene.layout import Furniture, Layout, inside_room, items_footprints

MAX_WALKER_STEP_M = min(CLUTTER_KINDS["person"].size_min[:2])  # a person's least depth: its poses overlap step to step


@dataclass(frozen=True)
class ClutterConfig:
    """How many unmapped items an episode gets and where (``env.clutter``; docs/env.md). The
    defaults here add none (the bare simulator); ``conf/env/default.yaml`` turns clutter on for the
    project's task.

    Attributes:
        min_count, max_count: items per episode, drawn uniformly in ``[min_count, max_count]``;
            ``max_count: 0`` turns clutter off (whatever ``min_count`` says).
        blocking: this many of them (at most the count) block the planned path: the robot's disc
            swept along the path would touch them.
        kinds: clutter kinds to draw from (``abn_torchrl.scene.clutter.CLUTTER_KINDS``).
        lateral_m: a blocking item's centre lies within this of the path.
        near_path_m: the other items' centres lie within this of the path.
        keep_clear_m: no item within this of the start or the goal.
        reach_margin_m: the goal must stay reachable through gaps of ``2 * (robot_radius + this)``.
        max_tries: draws of the whole set before the episode's start and goal are redrawn.
        walkers: this many persons besides those items walk across the planned path while the episode runs,
            back and forth over a way centred on the path of half to all of ``walker_span_m``, ``walker_speed_m``
            per env step, waiting while their next position would touch the robot (:class:`Walker`); 0 (the
            default): all stand still.
    """

    min_count: int = 0
    max_count: int = 0
    blocking: int = 1
    kinds: tuple[str, ...] = tuple(CLUTTER_KINDS)
    lateral_m: float = 0.3
    near_path_m: float = 1.2
    keep_clear_m: float = 1.0
    reach_margin_m: float = 0.15
    max_tries: int = 30
    walkers: int = 0
    walker_span_m: float = 1.6
    walker_speed_m: float = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "kinds", (self.kinds,) if isinstance(self.kinds, str) else tuple(self.kinds))
        for name in ("min_count", "max_count", "blocking", "max_tries", "walkers"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise ValueError(f"clutter.{name} must be a non-negative integer, got {value!r}")
        if self.max_count > 0 and self.min_count > self.max_count:
            raise ValueError(f"clutter.min_count ({self.min_count}) must not exceed max_count ({self.max_count})")
        if self.max_tries < 1:
            raise ValueError(f"clutter.max_tries must be at least 1, got {self.max_tries}")
        unknown = [kind for kind in self.kinds if kind not in CLUTTER_KINDS]
        if unknown or not self.kinds:
            raise ValueError(f"clutter.kinds: unknown or empty {list(self.kinds)}; choose from {list(CLUTTER_KINDS)}")
        for name in ("lateral_m", "near_path_m", "keep_clear_m", "reach_margin_m"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or isinstance(value, bool) or value < 0:
                raise ValueError(f"clutter.{name} must be a non-negative number, got {value!r}")
        for name in ("walker_span_m", "walker_speed_m"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or isinstance(value, bool) or value <= 0:
                raise ValueError(f"clutter.{name} must be a positive number, got {value!r}")
        if self.walker_speed_m > MAX_WALKER_STEP_M:
            raise ValueError(
                f"clutter.walker_speed_m must be at most {MAX_WALKER_STEP_M} m per step (a person's least "
                f"depth: a longer step could pass the robot between two checks), got {self.walker_speed_m}"
            )

    @property
    def enabled(self) -> bool:
        return self.max_count > 0 or self.walkers > 0


@dataclass(frozen=True)
class Walker:
    """A person who walks back and forth between ``a`` and ``b`` (x, y) at ``speed_m`` per env step, starting
    ``phase_m`` along the way there and back; ``person`` gives its kind, size and colours."""

    person: Furniture
    a: tuple[float, float]
    b: tuple[float, float]
    phase_m: float
    speed_m: float

    def at(self, walked_m: float) -> Furniture:
        """The person after walking ``walked_m`` metres from where the episode starts it, facing its way."""
        span = math.dist(self.a, self.b)
        s = (self.phase_m + walked_m) % (2 * span)
        there = s < span
        t = s / span if there else 2 - s / span
        (ax, ay), (bx, by) = self.a, self.b
        heading = math.atan2(by - ay, bx - ax) + (0.0 if there else math.pi)
        position = (ax + t * (bx - ax), ay + t * (by - ay))
        return dataclasses.replace(self.person, position=position, yaw=heading - math.pi / 2)  # a person faces +y

    def route(self, step_m: float = 0.1) -> list[Furniture]:
        """The person at most ``step_m`` apart from ``a`` to ``b``, both ends included, facing either way: every
        place it can stand, to check where it walks (whatever its phase)."""
        (ax, ay), (bx, by) = self.a, self.b
        heading = math.atan2(by - ay, bx - ax)
        ts = np.linspace(0.0, 1.0, max(2, math.ceil(math.dist(self.a, self.b) / step_m) + 1))
        return [
            dataclasses.replace(self.person, position=(ax + t * (bx - ax), ay + t * (by - ay)), yaw=yaw)
            for t in ts
            for yaw in (heading - math.pi / 2, heading + math.pi / 2)  # there and back (a person faces +y)
        ]


def _along(path: np.ndarray, s: float) -> tuple[np.ndarray, np.ndarray]:
    """The point at arc length ``s`` of a polyline and the unit normal (left) of its segment there."""
    lengths = np.linalg.norm(np.diff(path, axis=0), axis=1)
    k = int(np.searchsorted(np.cumsum(lengths), s, side="right").clip(0, len(lengths) - 1))
    t = (s - lengths[:k].sum()) / max(lengths[k], 1e-9)
    direction = (path[k + 1] - path[k]) / max(lengths[k], 1e-9)
    return path[k] + t * (path[k + 1] - path[k]), np.array([-direction[1], direction[0]])


def _length(path: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def densify(path: np.ndarray, step: float = 0.02) -> np.ndarray:
    """Points along a polyline no more than ``step`` apart (its vertices included)."""
    pieces = [np.linspace(a, b, max(2, math.ceil(np.linalg.norm(b - a) / step) + 1))
              for a, b in zip(path[:-1], path[1:], strict=True)]  # fmt: skip
    return np.concatenate(pieces)


class ClutterPlacer:
    """Draws an episode's clutter after planning: items that the planner's map does not hold.

    Rules: ``blocking`` items on the path (the robot swept along the planned path would touch
    them), the others beside it; none within ``keep_clear_m`` of start or goal, none overlapping a
    wall, furniture or another item, all inside the room; the set is kept only if the goal stays
    reachable for the robot (a connected free region of the true map), otherwise it is redrawn.
    ``contact_margin`` is the env's ``collision_margin``: the robot fits where its clearance is at least
    ``robot_radius`` plus this, which is where a covered sub-goal is reached from (placement ignores it).
    """

    def __init__(self, config: ClutterConfig, robot_radius: float, robot_height: float,
                 contact_margin: float = 0.0) -> None:  # fmt: skip
        self.config = config
        self.robot_radius = robot_radius
        self.robot_height = robot_height
        self.contact_margin = contact_margin

    def place(
        self,
        layout: Layout,
        clearance: ClearanceMap,
        path: np.ndarray,
        start,
        goal,
        rng: np.random.Generator,
        walkers: tuple[Walker, ...] = (),
    ) -> tuple[Furniture, ...] | None:
        """Clutter for one episode in ``layout`` (the true home without clutter, whose clearance
        grid is ``clearance``) along ``path``, clear of the ways of ``walkers``, or None if no valid set
        was found in ``max_tries``."""  # fmt: skip
        cfg = self.config
        count = int(rng.integers(cfg.min_count, cfg.max_count + 1)) if cfg.max_count else 0  # walkers alone
        if count == 0:
            return ()
        obstacles = self._mapped(layout) + [pose.rect for walker in walkers for pose in walker.route()]
        dense_path = densify(path)
        for _ in range(cfg.max_tries):
            items: list[Furniture] = []
            for i in range(count):
                item = self._draw_item(layout, path, dense_path, start, goal, obstacles, items, i < cfg.blocking, rng)
                if item is None:
                    break
                items.append(item)
            if len(items) == count and self._goal_reachable(clearance, items, start, goal):
                return tuple(items)
        return None

    def place_walkers(self, layout: Layout, path: np.ndarray, start, goal, rng) -> tuple[Walker, ...] | None:
        """``walkers`` persons crossing ``path`` (at a uniform arc length, across it, over a way of half to all of
        ``walker_span_m``, the shorter ones for the narrower places), each of whose poses along
        its way keeps clear of the start and goal and overlaps no wall, furniture or other walker's way; None if
        one finds no room in 50 draws. Drawn before the standing items (which keep off their ways); without
        walkers nothing is drawn, so the episode stream is that of the same seed before walkers existed."""
        cfg, placed, obstacles, length = self.config, [], self._mapped(layout), _length(path)
        spec, walkers = CLUTTER_KINDS["person"], []
        for _ in range(cfg.walkers):
            for _ in range(50):
                size = tuple(float(v) for v in rng.uniform(spec.size_min, spec.size_max))
                point, normal = _along(path, float(rng.uniform(0.0, length)))
                half = float(rng.uniform(cfg.walker_span_m / 4, cfg.walker_span_m / 2))  # a narrow place, a shorter way
                ends = [point - half * normal, point + half * normal]
                a, b = ends if rng.random() < 0.5 else ends[::-1]
                person = Furniture("person", (0.0, 0.0), 0.0, size, variant=int(rng.integers(2**16)))
                walker = Walker(person, tuple(map(float, a)), tuple(map(float, b)),
                                float(rng.uniform(0.0, 4 * half)), cfg.walker_speed_m)  # fmt: skip
                route = walker.route()
                if all(self._fits(pose, layout, start, goal, obstacles, placed) for pose in route):
                    walkers.append(walker)
                    placed += route
                    break
            else:
                return None
        return tuple(walkers)

    def _draw_item(self, layout, path, dense_path, start, goal, obstacles, placed, blocking, rng) -> Furniture | None:
        cfg, length = self.config, _length(path)
        for _ in range(50):
            kind = cfg.kinds[int(rng.integers(len(cfg.kinds)))]
            spec = CLUTTER_KINDS[kind]
            size = tuple(float(v) for v in rng.uniform(spec.size_min, spec.size_max))
            point, normal = _along(path, float(rng.uniform(0.0, length)))
            spread = cfg.lateral_m if blocking else cfg.near_path_m
            offset = rng.uniform(-spread, spread)
            centre = point + offset * normal
            item = Furniture(
                kind, (float(centre[0]), float(centre[1])), float(rng.uniform(-math.pi, math.pi)), size,
                variant=int(rng.integers(2**16)),
            )  # fmt: skip
            if not self._fits(item, layout, start, goal, obstacles, placed):
                continue
            if not blocking:
                return item
            if (items_footprints((item,), self.robot_height).clearance(dense_path) < self.robot_radius).any():
                return item
        return None

    def _mapped(self, layout: Layout) -> list:
        """The rects of what the map holds below the robot's height: wall pieces and furniture."""
        return [box.rect for box in layout.wall_boxes() if box.z0 < self.robot_height] + [
            item.rect for item in layout.furniture
        ]

    def _fits(self, item: Furniture, layout: Layout, start, goal, obstacles, placed) -> bool:
        if not inside_room(item, layout.size):
            return False
        keep = self.config.keep_clear_m
        ends = np.array([start[:2], goal])
        outline = Footprints(rects=item.rect[None], circles=np.zeros((0, 3)))
        if (outline.clearance(ends) < keep).any():
            return False
        return not any(rects_overlap(item.rect, other) for other in [*obstacles, *(p.rect for p in placed)])

    def true_clearance(self, clearance: ClearanceMap, items) -> np.ndarray:
        """The clearance grid of the true map: ``clearance`` (the home) with the clutter ``items`` added;
        only the cells within reach of an item are recomputed."""
        values = clearance.values.copy()
        for item in items:
            reach = math.hypot(item.size[0], item.size[1]) / 2 + self.robot_radius + self.config.reach_margin_m
            rows, cols = _window(clearance, item.position, reach)
            points = np.stack(np.meshgrid(clearance.xs[cols], clearance.ys[rows], indexing="xy"), axis=-1)
            near = items_footprints((item,), self.robot_height).clearance(points.reshape(-1, 2))
            values[rows, cols] = np.minimum(values[rows, cols], near.reshape(points.shape[:2]))
        return values

    def _goal_reachable(self, clearance: ClearanceMap, items: list[Furniture], start, goal) -> bool:
        """Whether start and goal lie in one connected region of the grid where the robot fits."""
        values = self.true_clearance(clearance, items)
        labels, _ = ndimage.label(values >= self.robot_radius + self.config.reach_margin_m)
        start_label = labels[_cell(clearance, start)]
        return start_label != 0 and start_label == labels[_cell(clearance, goal)]

    def subgoal_reach(self, clearance: ClearanceMap, items: tuple[Furniture, ...], subgoals: np.ndarray) -> np.ndarray:
        """Per sub-goal, how far the nearest point where the robot fits without a crash (``contact_margin``
        included) is (0 where it fits on the sub-goal itself): a sub-goal inside or beside an item is reached
        from that far."""
        fits = self.robot_radius + self.contact_margin
        free = self.true_clearance(clearance, items) >= fits
        reach = np.zeros(len(subgoals))
        search = max((math.hypot(item.size[0], item.size[1]) / 2 for item in items), default=0.0) + fits
        for i, point in enumerate(subgoals):
            if free[_cell(clearance, point)]:
                continue
            rows, cols = _window(clearance, point, search)
            ys, xs = np.nonzero(free[rows, cols])
            if len(xs):
                distances = np.hypot(clearance.xs[cols][xs] - point[0], clearance.ys[rows][ys] - point[1])
                reach[i] = float(distances.min())
        return reach


def _window(clearance: ClearanceMap, centre, radius: float) -> tuple[slice, slice]:
    """Row and column slices of the grid cells within ``radius`` (a square) of ``centre``."""
    cols = slice(*np.searchsorted(clearance.xs, [centre[0] - radius, centre[0] + radius]))
    rows = slice(*np.searchsorted(clearance.ys, [centre[1] - radius, centre[1] + radius]))
    return rows, cols


def _cell(clearance: ClearanceMap, point) -> tuple[int, int]:
    col = min(int((point[0] - clearance.bounds[0]) / clearance.resolution), len(clearance.xs) - 1)
    row = min(int((point[1] - clearance.bounds[2]) / clearance.resolution), len(clearance.ys) - 1)
    return row, col
