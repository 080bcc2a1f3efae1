"""Home layouts as data: rooms, walls with door gaps and furniture, loaded from ``conf/scene/*.yaml``."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from abn_torchrl.config import CONF_DIR
from abn_torchrl.scene.clutter import CLUTTER_KINDS
from abn_torchrl.scene.furniture import KINDS, Part, furniture_parts
from abn_torchrl.scene.geometry import Footprints, rect_corners, rects_overlap

SCENE_DIR = CONF_DIR / "scene"
DOOR_HEIGHT = 2.05


@dataclass(frozen=True)
class Furniture:
    """One item: ``kind`` (a furniture or clutter kind) placed at ``position`` (x, y) with ``yaw``
    (rad) and bounding ``size``; ``variant`` picks its colours from the appearance's palettes."""

    kind: str
    position: tuple[float, float]
    yaw: float
    size: tuple[float, float, float]
    variant: int = 0

    def parts(self) -> list[Part]:
        if self.kind in CLUTTER_KINDS:
            return CLUTTER_KINDS[self.kind].parts(*self.size)
        return furniture_parts(self.kind, self.size)

    @property
    def rect(self) -> np.ndarray:
        """The bounding footprint ``(cx, cy, hx, hy, yaw)``."""
        return np.array([*self.position, self.size[0] / 2, self.size[1] / 2, self.yaw])


@dataclass(frozen=True)
class Wall:
    """An interior wall from ``start`` to ``end`` with door gaps ``doors`` = [(from_m, to_m)] along it."""

    start: tuple[float, float]
    end: tuple[float, float]
    thickness: float
    doors: tuple[tuple[float, float], ...] = ()

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)

    def piece(self, a: float, b: float, z0: float, z1: float) -> WallBox:
        """The solid box from ``a`` to ``b`` metres along the wall, from height ``z0`` to ``z1``."""
        direction = np.subtract(self.end, self.start) / self.length
        centre = np.asarray(self.start) + direction * (a + b) / 2
        yaw = math.atan2(direction[1], direction[0])
        return WallBox((*centre, (b - a) / 2, self.thickness / 2, yaw), z0, z1)


@dataclass(frozen=True)
class WallBox:
    """A solid wall piece: a box with footprint ``(cx, cy, hx, hy, yaw)`` from height ``z0`` to ``z1``."""

    rect: tuple[float, float, float, float, float]
    z0: float
    z1: float


@dataclass(frozen=True)
class Layout:
    """A home: a rectangular room ``[0, size_x] x [0, size_y]`` with walls and furniture.

    ``start`` (x, y, yaw) and ``goal`` (x, y) fix the episode when given; otherwise both are sampled.
    ``clutter`` holds the episode's unmapped items: rendered and collided with like furniture, but
    on no layout file and not in the planner's map (:meth:`mapped` drops them).
    """

    name: str
    size: tuple[float, float]
    wall_height: float
    wall_thickness: float
    walls: tuple[Wall, ...] = ()
    furniture: tuple[Furniture, ...] = ()
    start: tuple[float, float, float] | None = None
    goal: tuple[float, float] | None = None
    clutter: tuple[Furniture, ...] = ()
    source: str = field(default="", compare=False)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return 0.0, self.size[0], 0.0, self.size[1]

    def wall_boxes(self) -> list[WallBox]:
        """Solid wall pieces: the four outer walls, interior walls split at doors, and door lintels."""
        sx, sy, t, h = *self.size, self.wall_thickness, self.wall_height
        boxes = [
            WallBox((sx / 2, -t / 2, sx / 2 + t, t / 2, 0.0), 0.0, h),
            WallBox((sx / 2, sy + t / 2, sx / 2 + t, t / 2, 0.0), 0.0, h),
            WallBox((-t / 2, sy / 2, t / 2, sy / 2, 0.0), 0.0, h),
            WallBox((sx + t / 2, sy / 2, t / 2, sy / 2, 0.0), 0.0, h),
        ]
        for wall in self.walls:
            edges = [0.0, *[x for door in sorted(wall.doors) for x in door], wall.length]
            for a, b in zip(edges[::2], edges[1::2], strict=True):
                if b > a:
                    boxes.append(wall.piece(a, b, 0.0, h))
            for a, b in sorted(wall.doors):
                boxes.append(wall.piece(a, b, DOOR_HEIGHT, h))
        return boxes

    def mapped(self) -> Layout:
        """The home as its map knows it: without the clutter."""
        return dataclasses.replace(self, clutter=()) if self.clutter else self

    def footprints(self, height: float, clutter: bool = True) -> Footprints:
        """Footprints of every wall piece, furniture and (unless ``clutter`` is false) clutter part
        that reaches below ``height`` metres."""
        walls = [box.rect for box in self.wall_boxes() if box.z0 < height]
        return items_footprints(self.furniture + (self.clutter if clutter else ()), height, walls)

    def randomized(self, rng: np.random.Generator, jitter_m: float, jitter_yaw: float, swap_prob: float) -> Layout:
        """A copy with furniture swapped (same kind, with probability ``swap_prob`` per pair) and
        jittered (uniform in +-``jitter_m`` and +-``jitter_yaw`` rad). A swap or move that would
        leave the room or overlap a wall or another item is dropped, so the result is a valid home."""
        items = list(self.furniture)
        walls = [box.rect for box in self.wall_boxes() if box.z0 == 0.0]

        def fits(candidates: dict[int, Furniture]) -> bool:
            """Whether replacing ``items[i]`` by each candidate keeps every item inside and apart."""
            placed = [candidates.get(j, item) for j, item in enumerate(items)]
            for i, item in candidates.items():
                others = walls + [o.rect for j, o in enumerate(placed) if j != i]
                if not inside_room(item, self.size) or any(rects_overlap(item.rect, o) for o in others):
                    return False
            return True

        for kind in sorted({item.kind for item in items}):
            idx = [i for i, item in enumerate(items) if item.kind == kind]
            for a, b in zip(idx[::2], idx[1::2], strict=False):
                if rng.random() < swap_prob:
                    ia, ib = items[a], items[b]
                    swapped = {
                        a: dataclasses.replace(ia, position=ib.position, yaw=ib.yaw),
                        b: dataclasses.replace(ib, position=ia.position, yaw=ia.yaw),
                    }
                    if fits(swapped):
                        items[a], items[b] = swapped[a], swapped[b]
        for i, item in enumerate(items):
            offset = rng.uniform(-jitter_m, jitter_m, size=2)
            moved = dataclasses.replace(
                item,
                position=(item.position[0] + offset[0], item.position[1] + offset[1]),
                yaw=item.yaw + rng.uniform(-jitter_yaw, jitter_yaw),
            )
            if fits({i: moved}):
                items[i] = moved
        return dataclasses.replace(self, furniture=tuple(items))


def items_footprints(items: tuple[Furniture, ...], height: float, rects: list | None = None) -> Footprints:
    """Footprints of the parts of ``items`` that reach below ``height`` metres, after ``rects``."""
    rects, circles = list(rects or []), []
    for item in items:
        cos, sin = math.cos(item.yaw), math.sin(item.yaw)
        for part in item.parts():
            if part.z_range[0] >= height:
                continue
            px, py, _ = part.center
            cx = item.position[0] + cos * px - sin * py
            cy = item.position[1] + sin * px + cos * py
            if part.shape == "box":
                rects.append((cx, cy, part.half[0], part.half[1], item.yaw))
            else:
                circles.append((cx, cy, part.half[0]))
    return Footprints(
        rects=np.asarray(rects, dtype=np.float64).reshape(-1, 5),
        circles=np.asarray(circles, dtype=np.float64).reshape(-1, 3),
    )


def inside_room(item: Furniture, size: tuple[float, float]) -> bool:
    corners = rect_corners(*item.rect)
    return bool(
        (corners >= -1e-9).all() and (corners[:, 0] <= size[0] + 1e-9).all() and (corners[:, 1] <= size[1] + 1e-9).all()
    )


class LayoutError(ValueError):
    """A layout file that does not describe a valid home."""


def available_scenes() -> list[str]:
    """Names of every scene file shipped in ``conf/scene/``: layouts and generators of homes."""
    return sorted(path.stem for path in SCENE_DIR.glob("*.yaml"))


def available_layouts() -> list[str]:
    """Names of the hand-made layouts shipped in ``conf/scene/`` (one home each; no generators)."""
    return [name for name in available_scenes() if not _is_generator(SCENE_DIR / f"{name}.yaml")]


def _is_generator(path: Path) -> bool:
    with open(path) as f:
        return any(line.startswith("generator:") for line in f)


def resolve_scene_path(name_or_path: str | Path) -> Path:
    """The file of a shipped scene name (``"living_room"``) or a YAML path; it must exist."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = SCENE_DIR / f"{name_or_path}.yaml"
        if not path.is_file():
            raise LayoutError(f"unknown layout {str(name_or_path)!r}; shipped: {available_scenes()}")
    if not path.is_file():
        raise LayoutError(f"layout file {path} does not exist")
    return path


def read_scene_file(name_or_path: str | Path) -> tuple[dict, Path]:
    """The parsed YAML of a scene file, by shipped name (``"living_room"``) or path, and its path."""
    path = resolve_scene_path(name_or_path)
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except yaml.YAMLError as err:
        raise LayoutError(f"{path}: not valid YAML ({str(err).splitlines()[0]})") from None
    return data, path


def load_layout(name_or_path: str | Path) -> Layout:
    """Load and validate a layout by shipped name (``"living_room"``) or by YAML path."""
    data, path = read_scene_file(name_or_path)
    if isinstance(data, dict) and "generator" in data:
        raise LayoutError(f"{path} is a generator of homes, not one layout: load it with load_homes()")
    return parse_layout(data, source=str(path))


def parse_layout(data: dict, source: str = "<dict>") -> Layout:
    """Build a :class:`Layout` from parsed YAML, raising :class:`LayoutError` naming the bad entry."""

    def fail(message: str) -> LayoutError:
        return LayoutError(f"{source}: {message}")

    if not isinstance(data, dict):
        raise fail("expected a mapping at the top level")
    unknown = set(data) - {"name", "size", "wall_height", "wall_thickness", "walls", "furniture", "start", "goal"}
    if unknown:
        raise fail(f"unknown keys {sorted(unknown)}")
    try:
        size = tuple(float(v) for v in data["size"])
        wall_height = float(data.get("wall_height", 2.5))
        wall_thickness = float(data.get("wall_thickness", 0.1))
    except (KeyError, TypeError, ValueError) as err:
        raise fail(f"'size' must be [x, y] in metres ({err})") from None
    if len(size) != 2 or min(size) <= 0:
        raise fail(f"'size' must be two positive numbers, got {data['size']}")
    if wall_height <= 0 or wall_thickness <= 0:
        raise fail("'wall_height' and 'wall_thickness' must be positive")

    def inside(x: float, y: float) -> bool:
        return 0 <= x <= size[0] and 0 <= y <= size[1]

    walls = []
    for i, entry in enumerate(data.get("walls") or []):
        if not isinstance(entry, dict):
            raise fail(f"walls[{i}] must be a mapping with 'start', 'end' and optional 'doors', got {entry!r}")
        try:
            wall = Wall(
                start=tuple(map(float, entry["start"])),
                end=tuple(map(float, entry["end"])),
                thickness=float(entry.get("thickness", wall_thickness)),
                doors=tuple(tuple(map(float, door)) for door in entry.get("doors", ())),
            )
        except KeyError as err:
            raise fail(f"walls[{i}] needs {err.args[0]!r}") from None
        except (TypeError, ValueError) as err:
            raise fail(f"walls[{i}]: points and doors must be numbers ({err})") from None
        if not (inside(*wall.start) and inside(*wall.end)) or wall.length <= 0:
            raise fail(f"walls[{i}] from {wall.start} to {wall.end} is not a segment inside the room {size}")
        for a, b in wall.doors:
            if not 0 <= a < b <= wall.length:
                raise fail(f"walls[{i}] door ({a}, {b}) is not within the wall's length {wall.length:.2f}")
        walls.append(wall)

    furniture = []
    for i, entry in enumerate(data.get("furniture") or []):
        if not isinstance(entry, dict):
            raise fail(f"furniture[{i}] must be a mapping with 'kind', 'position' and 'size', got {entry!r}")
        kind = entry.get("kind")
        if kind not in KINDS:
            raise fail(f"furniture[{i}] has unknown kind {kind!r}; known kinds: {sorted(KINDS)}")
        try:
            item = Furniture(
                kind=kind,
                position=tuple(map(float, entry["position"])),
                yaw=math.radians(float(entry.get("yaw_deg", 0.0))),
                size=tuple(map(float, entry["size"])),
            )
        except KeyError as err:
            raise fail(f"furniture[{i}] ({kind}) needs {err.args[0]!r}") from None
        except (TypeError, ValueError) as err:
            raise fail(f"furniture[{i}] ({kind}): position, yaw_deg and size must be numbers ({err})") from None
        if len(item.size) != 3 or min(item.size) <= 0:
            raise fail(f"furniture[{i}] ({kind}) size must be three positive numbers, got {entry['size']}")
        if not inside_room(item, size):
            raise fail(f"furniture[{i}] ({kind}) at {item.position} extends outside the room {size}")
        furniture.append(item)

    layout = Layout(
        name=str(data.get("name", Path(source).stem)),
        size=size,
        wall_height=wall_height,
        wall_thickness=wall_thickness,
        walls=tuple(walls),
        furniture=tuple(furniture),
        start=_point(data, "start", 3, fail),
        goal=_point(data, "goal", 2, fail),
        source=source,
    )
    footprints = layout.footprints(height=DOOR_HEIGHT)  # everything a standing robot could be inside
    for key in ("start", "goal"):
        point = getattr(layout, key)
        if point is None:
            continue
        if not inside(*point[:2]):
            raise fail(f"{key} {point[:2]} lies outside the room {size}")
        if footprints.clearance(np.asarray(point[:2]))[0] <= 0:
            raise fail(f"{key} {point[:2]} lies inside furniture or a wall")
    return layout


def _point(data: dict, key: str, n: int, fail) -> tuple | None:
    if data.get(key) is None:
        return None
    try:
        values = tuple(float(v) for v in data[key])
    except (TypeError, ValueError):
        raise fail(f"'{key}' must be {n} numbers, got {data[key]!r}") from None
    if len(values) != n:
        raise fail(f"'{key}' must have {n} numbers, got {data[key]}")
    if n == 3:
        values = (values[0], values[1], math.radians(values[2]))
    return values
