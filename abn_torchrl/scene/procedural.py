"""Procedural homes: a seeded generator of valid, connected rooms for training on many homes.

A generator file in ``conf/scene/`` (``generator: procedural``, e.g. ``procedural.yaml``) stands
for a pool of ``pool_size`` homes drawn from its ``seed``. Each home is a rectangular room with
0-2 partitions (each with a door), furniture placed by kind rules (storage and beds against a wall,
a table with chairs around it, armchairs, plants and lamps on free floor), and goes through
:func:`~abn_torchrl.scene.layout.parse_layout` like a hand-made file. An item is kept only if the
floor where the robot fits stays one connected region, and door approaches stay free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from abn_torchrl.scene.geometry import ClearanceMap, rects_overlap
from abn_torchrl.scene.layout import Furniture, Layout, LayoutError, inside_room, items_footprints, parse_layout

# kind -> (min size, max size) as (length, depth, height) in metres
SIZES = {
    "sofa": ((1.6, 0.8, 0.8), (2.4, 1.0, 0.9)),
    "armchair": ((0.8, 0.8, 0.8), (1.0, 0.9, 0.9)),
    "table": ((0.9, 0.7, 0.72), (1.6, 1.0, 0.78)),
    "coffee_table": ((0.8, 0.5, 0.38), (1.2, 0.7, 0.45)),
    "desk": ((1.0, 0.6, 0.72), (1.6, 0.8, 0.78)),
    "chair": ((0.42, 0.42, 0.85), (0.5, 0.5, 0.95)),
    "shelf": ((0.8, 0.3, 1.2), (1.6, 0.45, 2.0)),
    "bed": ((1.9, 0.9, 0.8), (2.1, 1.6, 1.0)),
    "tv_stand": ((1.2, 0.4, 1.0), (1.8, 0.5, 1.2)),
    "wardrobe": ((0.8, 0.55, 1.8), (1.4, 0.65, 2.1)),
    "cabinet": ((0.6, 0.4, 0.6), (1.4, 0.55, 1.0)),
    "lamp": ((0.3, 0.3, 1.3), (0.45, 0.45, 1.7)),
    "plant": ((0.35, 0.35, 0.7), (0.6, 0.6, 1.3)),
}
AGAINST_WALL = ("sofa", "desk", "shelf", "bed", "tv_stand", "wardrobe", "cabinet")
FREE_STANDING = ("armchair", "coffee_table", "plant", "lamp")


@dataclass(frozen=True)
class ProceduralConfig:
    """The generator's options, the keys of a ``generator: procedural`` file besides ``name``."""

    seed: int = 0
    pool_size: int = 32
    size_x: tuple[float, float] = (5.0, 9.0)
    size_y: tuple[float, float] = (5.0, 8.0)
    partitions: tuple[int, int] = (0, 2)
    door_width: tuple[float, float] = (0.9, 1.4)
    furniture: tuple[int, int] = (6, 12)
    table_chairs: tuple[int, int] = (0, 4)
    wall_height: float = 2.5
    wall_thickness: float = 0.1
    free_clearance: float = 0.4
    max_tries: int = 200

    def __post_init__(self) -> None:
        for name in ("size_x", "size_y", "partitions", "door_width", "furniture", "table_chairs"):
            low, high = getattr(self, name)
            if not 0 <= low <= high:
                raise ValueError(f"{name} must be a range [low, high] with 0 <= low <= high, got {[low, high]}")
        if min(self.size_x[0], self.size_y[0]) < 3.0:
            raise ValueError(f"rooms need at least 3 m a side, got size_x {self.size_x}, size_y {self.size_y}")
        if self.partitions[1] > 2:
            raise ValueError(f"partitions: at most 2, got {self.partitions}")
        if self.pool_size < 1:
            raise ValueError(f"pool_size must be at least 1, got {self.pool_size}")


def generate_pool(name: str, config: ProceduralConfig, source: str = "<procedural>") -> list[Layout]:
    """The pool of homes ``name_000``, ``name_001``, ... drawn from ``config.seed``: the same seed
    always gives the same homes."""
    return [generate_home(f"{name}_{i:03d}", config, np.random.default_rng([config.seed, i]), source)
            for i in range(config.pool_size)]  # fmt: skip


def generate_home(name: str, config: ProceduralConfig, rng: np.random.Generator, source: str) -> Layout:
    """One valid home; a draw whose free floor is too small or not connected is redrawn."""
    for _ in range(config.max_tries):
        layout = _draw_home(name, config, rng, source)
        if layout is not None:
            return layout
    raise LayoutError(f"{source}: no valid home in {config.max_tries} draws; widen the rooms or use less furniture")


def _draw_home(name: str, cfg: ProceduralConfig, rng: np.random.Generator, source: str) -> Layout | None:
    sx, sy = (round(float(rng.uniform(*r)), 1) for r in (cfg.size_x, cfg.size_y))
    walls, doors = _partitions(sx, sy, int(rng.integers(cfg.partitions[0], cfg.partitions[1] + 1)), cfg, rng)
    empty = parse_layout(
        {"name": name, "size": [sx, sy], "wall_height": cfg.wall_height, "wall_thickness": cfg.wall_thickness,
         "walls": walls}, source=source,
    )  # fmt: skip
    obstacles = [box.rect for box in empty.wall_boxes() if box.z0 == 0.0]
    door_zones = [np.array([x, y, hx, hy, yaw]) for x, y, hx, hy, yaw in doors]
    grid = ClearanceMap(empty.footprints(1.0), empty.bounds)  # the planner's grid: connected where it plans
    values = grid.values
    wall_sides = _wall_sides(empty)
    placed: list[Furniture] = []

    def try_add(items: list[Furniture]) -> bool:
        nonlocal values
        for item in items:
            if not inside_room(item, (sx, sy)):
                return False
            others = obstacles + door_zones + [p.rect for p in placed]
            if any(rects_overlap(item.rect, other) for other in others):
                return False
        candidate = values.copy()
        for item in items:  # only cells within reach of the item can change
            reach = math.hypot(*item.size[:2]) / 2 + cfg.free_clearance
            cols = slice(*np.searchsorted(grid.xs, [item.position[0] - reach, item.position[0] + reach]))
            rows = slice(*np.searchsorted(grid.ys, [item.position[1] - reach, item.position[1] + reach]))
            window = np.stack(np.meshgrid(grid.xs[cols], grid.ys[rows], indexing="xy"), axis=-1).reshape(-1, 2)
            near = items_footprints((item,), 1.0).clearance(window).reshape(candidate[rows, cols].shape)
            candidate[rows, cols] = np.minimum(candidate[rows, cols], near)
        if not _connected(candidate >= cfg.free_clearance):
            return False
        values = candidate
        placed.extend(items)
        return True

    target = int(rng.integers(cfg.furniture[0], cfg.furniture[1] + 1))
    n_chairs = int(rng.integers(cfg.table_chairs[0], cfg.table_chairs[1] + 1))
    if n_chairs:
        for _ in range(30):
            if try_add(_table_group(sx, sy, n_chairs, rng)):
                break
    attempts = 0
    while len(placed) < target and attempts < 40 * target:
        attempts += 1
        if rng.random() < 0.6:
            kind = AGAINST_WALL[int(rng.integers(len(AGAINST_WALL)))]
            item = _against_wall(kind, wall_sides[int(rng.integers(len(wall_sides)))], rng)
        else:
            kind = FREE_STANDING[int(rng.integers(len(FREE_STANDING)))]
            item = _free(kind, sx, sy, rng)
        if item is not None:
            try_add([item])
    free = values >= cfg.free_clearance
    if free.sum() * grid.resolution**2 < 0.35 * sx * sy:
        return None
    ys, xs = np.nonzero(free)
    if math.hypot(np.ptp(xs), np.ptp(ys)) * grid.resolution < 4.0:  # room for start and goal 2.5 m apart
        return None
    data = {
        "name": name, "size": [sx, sy], "wall_height": cfg.wall_height, "wall_thickness": cfg.wall_thickness,
        "walls": walls,
        "furniture": [{"kind": f.kind, "position": list(f.position), "yaw_deg": math.degrees(f.yaw),
                       "size": list(f.size)} for f in placed],
    }  # fmt: skip
    return parse_layout(data, source=source)


def _connected(free: np.ndarray) -> bool:
    _, count = ndimage.label(free)
    return count == 1


def _size(kind: str, rng: np.random.Generator) -> tuple[float, float, float]:
    low, high = SIZES[kind]
    return tuple(round(float(v), 2) for v in rng.uniform(low, high))


def _partitions(sx: float, sy: float, count: int, cfg: ProceduralConfig, rng: np.random.Generator):
    """Interior walls as layout entries, and a keep-free zone (cx, cy, hx, hy, yaw) at each door."""
    walls, zones = [], []
    vertical = bool(rng.random() < 0.5)
    first = float(round(rng.uniform(0.35, 0.65) * (sx if vertical else sy), 2))
    spans = [((first, 0.0), (first, sy))] if vertical else [((0.0, first), (sx, first))]
    if count == 2:
        side = bool(rng.random() < 0.5)
        if vertical:
            x0, x1 = (0.0, first) if side else (first, sx)
            y = float(round(rng.uniform(0.35, 0.65) * sy, 2))
            spans.append(((x0, y), (x1, y)))
        else:
            y0, y1 = (0.0, first) if side else (first, sy)
            x = float(round(rng.uniform(0.35, 0.65) * sx, 2))
            spans.append(((x, y0), (x, y1)))
    for start, end in spans[:count]:
        length = math.dist(start, end)
        width = float(rng.uniform(*cfg.door_width))
        a = float(round(rng.uniform(0.3, length - 0.3 - width), 2))
        walls.append({"start": list(start), "end": list(end), "thickness": cfg.wall_thickness,
                      "doors": [[a, a + width]]})  # fmt: skip
        direction = np.subtract(end, start) / length
        centre = np.asarray(start) + direction * (a + width / 2)
        zones.append((*centre, width / 2 + 0.1, 1.0, math.atan2(direction[1], direction[0])))
    return walls, zones


def _wall_sides(layout: Layout) -> list[tuple[np.ndarray, np.ndarray]]:
    """Wall faces items can stand against, as (point on the face, inward normal) segments:
    the outer walls and both faces of every solid interior wall piece."""
    sx, sy = layout.size
    sides = [
        (np.array([0.0, 0.0]), np.array([sx, 0.0]), np.array([0.0, 1.0])),
        (np.array([sx, sy]), np.array([0.0, sy]), np.array([0.0, -1.0])),
        (np.array([0.0, sy]), np.array([0.0, 0.0]), np.array([1.0, 0.0])),
        (np.array([sx, 0.0]), np.array([sx, sy]), np.array([-1.0, 0.0])),
    ]
    for box in layout.wall_boxes()[4:]:
        if box.z0 > 0.0:
            continue
        cx, cy, hx, hy, yaw = box.rect
        along, normal = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
        for sign in (1.0, -1.0):
            face = np.array([cx, cy]) + sign * hy * normal
            sides.append((face - hx * along, face + hx * along, sign * normal))
    return sides


def _against_wall(kind: str, side, rng: np.random.Generator) -> Furniture | None:
    a, b, normal = side
    size = _size(kind, rng)
    length = float(np.linalg.norm(b - a))
    if length < size[0] + 0.1:
        return None
    t = float(rng.uniform(size[0] / 2 + 0.05, length - size[0] / 2 - 0.05))
    centre = a + (b - a) / length * t + normal * (size[1] / 2 + 0.02)
    yaw = math.atan2(normal[1], normal[0]) - math.pi / 2  # the item's front (+y) faces away from the wall
    return Furniture(kind, (round(float(centre[0]), 3), round(float(centre[1]), 3)), yaw, size)


def _free(kind: str, sx: float, sy: float, rng: np.random.Generator) -> Furniture:
    size = _size(kind, rng)
    x, y = float(rng.uniform(0.3, sx - 0.3)), float(rng.uniform(0.3, sy - 0.3))
    return Furniture(kind, (round(x, 3), round(y, 3)), float(rng.uniform(-math.pi, math.pi)), size)


def _table_group(sx: float, sy: float, n_chairs: int, rng: np.random.Generator) -> list[Furniture]:
    """A table on free floor with ``n_chairs`` chairs pulled up to its long and short sides."""
    table = _free("table", sx, sy, rng)
    lx, ly, _ = table.size
    cos, sin = math.cos(table.yaw), math.sin(table.yaw)
    seats = [(0.0, ly / 2 + 0.3, math.pi), (0.0, -ly / 2 - 0.3, 0.0), (lx / 2 + 0.3, 0.0, math.pi / 2),
             (-lx / 2 - 0.3, 0.0, -math.pi / 2)]  # fmt: skip
    chairs = []
    for px, py, turn in [seats[i] for i in rng.permutation(4)[:n_chairs]]:
        x = table.position[0] + cos * px - sin * py
        y = table.position[1] + sin * px + cos * py
        chairs.append(Furniture("chair", (round(x, 3), round(y, 3)), table.yaw + turn, _size("chair", rng)))
    return [table, *chairs]
