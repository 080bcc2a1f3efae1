"""Furniture kinds as primitive parts.

Each kind is a function of the item's bounding size (length along the item's local x, depth along
local y, height) that returns its parts in the item frame (origin at the footprint centre, on the
floor). The renderer draws the parts and the collision map takes their footprints, so what the
camera sees and what the robot bumps into are the same geometry.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

Shape = Literal["box", "cylinder", "sphere"]


@dataclass(frozen=True)
class Part:
    """One primitive of a furniture item, in the item frame.

    Attributes:
        shape: ``"box"`` (``half`` = half extents x, y, z), ``"cylinder"`` (upright, ``half`` =
            (radius, radius, half height)) or ``"sphere"`` (``half`` = (r, r, r)).
        center: centre (x, y, z) in metres; z is the height of the centre above the floor.
        half: half extents as described above.
        material: appearance role, a key of :class:`~abn_torchrl.scene.appearance.Appearance`.
    """

    shape: Shape
    center: tuple[float, float, float]
    half: tuple[float, float, float]
    material: str

    @property
    def z_range(self) -> tuple[float, float]:
        return self.center[2] - self.half[2], self.center[2] + self.half[2]


def box_part(cx: float, cy: float, z0: float, z1: float, hx: float, hy: float, material: str) -> Part:
    return Part("box", (cx, cy, (z0 + z1) / 2), (hx, hy, (z1 - z0) / 2), material)


def _legs(lx: float, ly: float, z1: float, leg: float, material: str) -> list[Part]:
    inset_x, inset_y = lx / 2 - leg, ly / 2 - leg
    return [box_part(sx * inset_x, sy * inset_y, 0.0, z1, leg, leg, material) for sx in (-1, 1) for sy in (-1, 1)]


def sofa(lx: float, ly: float, h: float) -> list[Part]:
    seat_h, arm = 0.45 * h, 0.12 * lx
    return [
        box_part(0, 0.1 * ly, 0.05, seat_h, lx / 2 - arm, 0.4 * ly, "fabric"),
        box_part(0, -0.4 * ly, 0.05, h, lx / 2, 0.1 * ly, "fabric"),
        box_part(-lx / 2 + arm / 2, 0.05 * ly, 0.05, 0.7 * h, arm / 2, 0.45 * ly, "fabric"),
        box_part(lx / 2 - arm / 2, 0.05 * ly, 0.05, 0.7 * h, arm / 2, 0.45 * ly, "fabric"),
        box_part(0, 0, 0.0, 0.05, lx / 2 - 0.03, ly / 2 - 0.03, "dark_wood"),
    ]


def armchair(lx: float, ly: float, h: float) -> list[Part]:
    return sofa(lx, ly, h)


def table(lx: float, ly: float, h: float) -> list[Part]:
    top = 0.04
    return [box_part(0, 0, h - top, h, lx / 2, ly / 2, "wood"), *_legs(lx, ly, h - top, 0.035, "wood")]


def coffee_table(lx: float, ly: float, h: float) -> list[Part]:
    return [
        box_part(0, 0, h - 0.05, h, lx / 2, ly / 2, "glass"),
        box_part(0, 0, 0.1, 0.13, lx / 2 - 0.05, ly / 2 - 0.05, "dark_wood"),
        *_legs(lx, ly, h - 0.05, 0.03, "metal"),
    ]


def desk(lx: float, ly: float, h: float) -> list[Part]:
    return [
        box_part(0, 0, h - 0.04, h, lx / 2, ly / 2, "wood"),
        box_part(lx / 2 - 0.2, 0, 0.0, h - 0.04, 0.2, ly / 2 - 0.02, "wood"),
        box_part(-lx / 2 + 0.03, 0, 0.0, h - 0.04, 0.03, ly / 2 - 0.02, "wood"),
    ]


def chair(lx: float, ly: float, h: float, material: str = "wood") -> list[Part]:
    seat = 0.46
    return [
        box_part(0, 0, seat - 0.04, seat, lx / 2, ly / 2, material),
        box_part(0, -ly / 2 + 0.02, seat, h, lx / 2, 0.02, material),
        *_legs(lx, ly, seat - 0.04, 0.02, material),
    ]


def shelf(lx: float, ly: float, h: float) -> list[Part]:
    side = 0.02
    parts = [
        box_part(-lx / 2 + side, 0, 0, h, side, ly / 2, "wood"),
        box_part(lx / 2 - side, 0, 0, h, side, ly / 2, "wood"),
        box_part(0, -ly / 2 + 0.01, 0, h, lx / 2, 0.01, "dark_wood"),
    ]
    n_boards = max(2, int(h / 0.35))
    for i in range(n_boards + 1):
        z = i * (h - side) / n_boards
        parts.append(box_part(0, 0, z, z + side, lx / 2 - side, ly / 2, "wood"))
    for i in range(n_boards):
        z = i * (h - side) / n_boards + side
        parts.append(box_part(-lx / 6, 0.05 * ly, z, z + 0.22, lx / 4, 0.35 * ly, "books"))
    return parts


def bed(lx: float, ly: float, h: float) -> list[Part]:
    frame_h = 0.3
    return [
        box_part(0, 0, 0.0, frame_h, lx / 2, ly / 2, "dark_wood"),
        box_part(0.03 * lx, 0, frame_h, 0.5, 0.47 * lx, ly / 2 - 0.03, "bedding"),
        box_part(-lx / 2 + 0.03, 0, 0.0, h, 0.03, ly / 2, "dark_wood"),
        box_part(-lx / 2 + 0.2, 0, 0.5, 0.6, 0.12, 0.35 * ly, "fabric"),
    ]


def tv_stand(lx: float, ly: float, h: float) -> list[Part]:
    cabinet_h = 0.45
    return [
        box_part(0, 0, 0.0, cabinet_h, lx / 2, ly / 2, "dark_wood"),
        box_part(0, 0, cabinet_h, cabinet_h + 0.05, 0.08, 0.08, "metal"),
        box_part(0, 0, cabinet_h + 0.05, h, 0.4 * lx, 0.025, "screen"),
    ]


def wardrobe(lx: float, ly: float, h: float) -> list[Part]:
    return [
        box_part(0, 0, 0.0, h, lx / 2, ly / 2, "wood"),
        box_part(0.05, ly / 2 + 0.01, 0.9, 1.1, 0.015, 0.01, "metal"),
        box_part(-0.05, ly / 2 + 0.01, 0.9, 1.1, 0.015, 0.01, "metal"),
    ]


def cabinet(lx: float, ly: float, h: float) -> list[Part]:
    return [
        box_part(0, 0, 0.0, h, lx / 2, ly / 2, "dark_wood"),
        box_part(0, ly / 2 + 0.01, 0.7 * h, 0.75 * h, 0.1, 0.01, "metal"),
    ]


def lamp(lx: float, ly: float, h: float) -> list[Part]:
    r = min(lx, ly) / 2
    return [
        Part("cylinder", (0, 0, 0.015), (0.6 * r, 0.6 * r, 0.015), "metal"),
        Part("cylinder", (0, 0, (h - 0.3) / 2), (0.02, 0.02, (h - 0.3) / 2), "metal"),
        Part("cylinder", (0, 0, h - 0.15), (r, r, 0.15), "lampshade"),
    ]


def plant(lx: float, ly: float, h: float) -> list[Part]:
    r = min(lx, ly) / 2
    pot_h = 0.35 * h
    return [
        Part("cylinder", (0, 0, pot_h / 2), (0.7 * r, 0.7 * r, pot_h / 2), "ceramic"),
        Part("sphere", (0, 0, max(h - r, pot_h)), (r, r, r), "foliage"),
    ]


KINDS: dict[str, Callable[[float, float, float], list[Part]]] = {
    fn.__name__: fn
    for fn in (
        sofa,
        armchair,
        table,
        coffee_table,
        desk,
        chair,
        shelf,
        bed,
        tv_stand,
        wardrobe,
        cabinet,
        lamp,
        plant,
    )
}


def furniture_parts(kind: str, size: tuple[float, float, float]) -> list[Part]:
    """The parts of one furniture item of ``kind`` with bounding ``size`` (lx, ly, h) in metres."""
    if kind not in KINDS:
        raise ValueError(f"unknown furniture kind {kind!r}; known kinds: {sorted(KINDS)}")
    return KINDS[kind](*size)
