"""Tests of abn_torchrl.scene.topdown: the top-down PNG of a layout."""

from __future__ import annotations

import math

import imageio.v3 as iio
import numpy as np
import pytest

from abn_torchrl.scene import load_layout, save_topdown


@pytest.fixture(scope="module")
def layout():
    return load_layout("living_dining")


def overlays() -> dict:
    path = np.array([[1.0, 3.0], [3.0, 3.3], [5.5, 3.3], [7.0, 5.0]])
    return {
        "start": (1.0, 3.0, math.radians(30)),
        "goal": (7.0, 5.0),
        "path": path,
        "subgoals": path[1:],
        "trajectory": path + 0.1,
    }


def read_png(path) -> np.ndarray:
    assert path.is_file() and path.stat().st_size > 1000
    image = iio.imread(path)
    assert image.dtype == np.uint8
    assert image.ndim == 3 and image.shape[2] in (3, 4)
    height, width = image.shape[:2]
    assert 300 <= width <= 2000 and 300 <= height <= 2000
    return image[..., :3]


def test_save_topdown_writes_a_non_uniform_png(tmp_path, layout):
    written = save_topdown(tmp_path / "map.png", layout)
    assert written == tmp_path / "map.png"
    image = read_png(written)
    assert image.std() > 10
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 10


def test_save_topdown_with_overlays_draws_them(tmp_path, layout):
    plain = read_png(save_topdown(tmp_path / "plain.png", layout))
    marked = read_png(save_topdown(tmp_path / "marked.png", layout, **overlays()))
    assert plain.shape == marked.shape
    assert (np.abs(plain.astype(int) - marked.astype(int)).sum(axis=-1) > 0).mean() > 0.005


def test_save_topdown_creates_missing_directories(tmp_path, layout):
    target = tmp_path / "figures" / "maps" / "map.png"
    save_topdown(target, layout, start=(1.0, 3.0), goal=(7.0, 5.0))
    read_png(target)


def test_save_topdown_aspect_follows_the_room(tmp_path):
    wide = read_png(save_topdown(tmp_path / "wide.png", load_layout("living_dining")))  # 8 m x 7 m
    square = read_png(save_topdown(tmp_path / "square.png", load_layout("empty_room")))  # 5 m x 5 m
    assert wide.shape[1] == square.shape[1]
    assert wide.shape[0] < square.shape[0]


def test_a_walkers_way_is_drawn_in_the_clutter_colour(tmp_path, layout):
    plain = read_png(save_topdown(tmp_path / "plain.png", layout, **overlays()))
    walked = read_png(save_topdown(tmp_path / "walked.png", layout, **overlays(), walks=[((2.0, 1.0), (2.0, 2.5))]))

    def purple(image):  # pixels of CLUTTER_COLOR (the layout has no clutter; anti-aliasing gives a few)
        return int((np.abs(image.astype(int) - [0x7B, 0x3F, 0xA0]).sum(axis=-1) < 60).sum())

    assert purple(walked) > purple(plain) + 100  # a 1.5 m dashed line and its legend entry
