"""The simulated home: layouts as data, procedural homes, clutter kinds, appearances, the SAPIEN
renderer and top-down maps."""

from abn_torchrl.scene.appearance import APPEARANCES, Appearance, get_appearance
from abn_torchrl.scene.clutter import CLUTTER_KINDS
from abn_torchrl.scene.geometry import ClearanceMap, Footprints
from abn_torchrl.scene.homes import load_homes
from abn_torchrl.scene.layout import Furniture, Layout, LayoutError, Wall, available_layouts, load_layout, parse_layout
from abn_torchrl.scene.renderer import FLOOR, FURNITURE, SEMANTIC_CLASSES, SENSORS, WALL, CameraConfig, HomeRenderer
from abn_torchrl.scene.topdown import draw_layout, save_topdown

__all__ = [
    "APPEARANCES",
    "CLUTTER_KINDS",
    "FLOOR",
    "FURNITURE",
    "SEMANTIC_CLASSES",
    "SENSORS",
    "WALL",
    "Appearance",
    "CameraConfig",
    "ClearanceMap",
    "Footprints",
    "Furniture",
    "HomeRenderer",
    "Layout",
    "LayoutError",
    "Wall",
    "available_layouts",
    "draw_layout",
    "get_appearance",
    "load_homes",
    "load_layout",
    "parse_layout",
    "save_topdown",
]
