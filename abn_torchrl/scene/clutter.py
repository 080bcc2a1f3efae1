"""Clutter kinds: things that stand in a home but are on no map (boxes, baskets, luggage, a chair
left out, a person), as primitive parts like the furniture kinds.

Each kind is a function of the item's bounding size (lx, ly, h) and has a size range to draw from.
Their material roles are colour palettes of the appearance (``Appearance.palettes``), so every
item gets its own colours; the semantic class is ``furniture``, as for any obstacle.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from abn_torchrl.scene.furniture import Part, box_part, chair


def carton_box(lx: float, ly: float, h: float) -> list[Part]:
    return [
        box_part(0, 0, 0.0, h, lx / 2, ly / 2, "cardboard"),
        box_part(0, 0, h - 0.004, h + 0.003, lx / 2 + 0.003, 0.03, "tape"),
    ]


def laundry_basket(lx: float, ly: float, h: float) -> list[Part]:
    r = min(lx, ly) / 2
    return [
        Part("cylinder", (0, 0, (h - 0.03) / 2), (0.93 * r, 0.93 * r, (h - 0.03) / 2), "basket"),
        Part("cylinder", (0, 0, h - 0.015), (r, r, 0.015), "basket"),
        Part("sphere", (0.1 * r, 0, h - 0.15 * r), (0.65 * r, 0.65 * r, 0.65 * r), "clothing"),
    ]


def suitcase(lx: float, ly: float, h: float) -> list[Part]:
    """An upright suitcase: shell up to 80 % of ``h``, a pull-out handle above it, two wheels."""
    shell_top, post = 0.8 * h, 0.012
    return [
        box_part(0, 0, 0.05, shell_top, lx / 2, ly / 2, "suitcase"),
        box_part(-0.3 * lx, 0, shell_top, h - 0.02, post, post, "handle"),
        box_part(0.3 * lx, 0, shell_top, h - 0.02, post, post, "handle"),
        box_part(0, 0, h - 0.02, h, 0.3 * lx + post, 0.015, "handle"),
        Part("cylinder", (-0.35 * lx, -0.3 * ly, 0.025), (0.025, 0.025, 0.015), "handle"),
        Part("cylinder", (0.35 * lx, -0.3 * ly, 0.025), (0.025, 0.025, 0.015), "handle"),
    ]


def pulled_out_chair(lx: float, ly: float, h: float) -> list[Part]:
    """A chair left standing in the room, in one of the palette's paints."""
    return chair(lx, ly, h, material="chair_paint")


def person(lx: float, ly: float, h: float) -> list[Part]:
    """A standing person ``h`` tall, ``lx`` across the shoulders, facing local +y."""
    hip, shoulder, head_r = 0.48 * h, 0.82 * h, 0.065 * h
    arm = 0.045
    return [
        box_part(-0.22 * lx, 0, 0.0, hip, 0.075, 0.085, "trousers"),
        box_part(0.22 * lx, 0, 0.0, hip, 0.075, 0.085, "trousers"),
        box_part(0, 0, hip - 0.05, shoulder, lx / 2 - 2 * arm, 0.4 * ly, "shirt"),
        box_part(-lx / 2 + arm, 0, 0.46 * h, shoulder - 0.02, arm, 0.05, "shirt"),
        box_part(lx / 2 - arm, 0, 0.46 * h, shoulder - 0.02, arm, 0.05, "shirt"),
        box_part(-lx / 2 + arm, 0, 0.40 * h, 0.46 * h, arm - 0.005, 0.045, "skin"),
        box_part(lx / 2 - arm, 0, 0.40 * h, 0.46 * h, arm - 0.005, 0.045, "skin"),
        Part("sphere", (0, 0.01, h - head_r), (head_r, head_r, head_r), "skin"),
        Part("sphere", (0, -0.015, h - 0.85 * head_r), (1.02 * head_r, 1.02 * head_r, 1.02 * head_r), "hair"),
    ]


@dataclass(frozen=True)
class ClutterKind:
    """A clutter kind: its parts and the range of bounding sizes (lx, ly, h) drawn per item."""

    parts: Callable[[float, float, float], list[Part]]
    size_min: tuple[float, float, float]
    size_max: tuple[float, float, float]


CLUTTER_KINDS: dict[str, ClutterKind] = {
    "carton_box": ClutterKind(carton_box, (0.35, 0.30, 0.30), (0.65, 0.50, 0.60)),
    "laundry_basket": ClutterKind(laundry_basket, (0.42, 0.42, 0.35), (0.58, 0.58, 0.55)),
    "suitcase": ClutterKind(suitcase, (0.40, 0.22, 0.70), (0.55, 0.30, 0.95)),
    "pulled_out_chair": ClutterKind(pulled_out_chair, (0.42, 0.42, 0.85), (0.50, 0.50, 0.95)),
    "person": ClutterKind(person, (0.38, 0.22, 1.55), (0.48, 0.30, 1.90)),
}
