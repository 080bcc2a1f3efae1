"""Tests of abn_torchrl.scene.geometry against hand-computed distances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from abn_torchrl.scene import ClearanceMap, Footprints, load_layout
from abn_torchrl.scene.geometry import rect_corners, rects_overlap

# a 2 m x 1 m rectangle centred at (1, 2), turned 30 degrees counter-clockwise
RECT = (1.0, 2.0, 1.0, 0.5, math.radians(30))
CIRCLE = (4.0, 4.0, 0.5)


def rect_only(*rects) -> Footprints:
    return Footprints(rects=np.array(rects, dtype=float).reshape(-1, 5), circles=np.zeros((0, 3)))


def circle_only(*circles) -> Footprints:
    return Footprints(rects=np.zeros((0, 5)), circles=np.array(circles, dtype=float).reshape(-1, 3))


def rect_point(local_x: float, local_y: float, rect=RECT) -> np.ndarray:
    """World coordinates of a point given in the rectangle's own frame."""
    cx, cy, _, _, yaw = rect
    cos, sin = math.cos(yaw), math.sin(yaw)
    return np.array([cx + cos * local_x - sin * local_y, cy + sin * local_x + cos * local_y])


# --- Footprints.clearance: rotated rectangle ---------------------------------------------------


@pytest.mark.parametrize("local", [(0.0, 0.0), (0.9, 0.4), (-0.99, -0.49), (1.0, 0.5)])
def test_rect_clearance_is_zero_inside_and_on_the_boundary(local):
    assert rect_only(RECT).clearance(rect_point(*local))[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(
    ("local", "expected"),
    [
        ((1.7, 0.0), 0.7),  # beyond the +x end
        ((-1.25, 0.0), 0.25),  # beyond the -x end
        ((0.0, 0.8), 0.3),  # above the long side
        ((0.3, -1.5), 1.0),  # below the long side, off-centre
    ],
)
def test_rect_clearance_along_its_axes(local, expected):
    assert rect_only(RECT).clearance(rect_point(*local))[0] == pytest.approx(expected)


def test_rect_clearance_diagonally_off_a_corner():
    # 0.3 past the end and 0.4 past the side of corner (1, 0.5): a 3-4-5 triangle
    assert rect_only(RECT).clearance(rect_point(1.3, 0.9))[0] == pytest.approx(0.5)
    assert rect_only(RECT).clearance(rect_point(-1.6, -1.3))[0] == pytest.approx(1.0)


def test_rect_clearance_uses_the_rotation():
    # 1.2 m along world x from the centre is (1.04, -0.6) in the rectangle's frame: past the corner
    point = np.array([2.2, 2.0])
    expected = math.hypot(1.2 * math.cos(math.radians(30)) - 1.0, 1.2 * math.sin(math.radians(30)) - 0.5)
    assert rect_only(RECT).clearance(point)[0] == pytest.approx(expected)
    assert rect_only((1.0, 2.0, 1.0, 0.5, 0.0)).clearance(point)[0] == pytest.approx(0.2)


# --- Footprints.clearance: circle --------------------------------------------------------------


@pytest.mark.parametrize("point", [(4.0, 4.0), (4.3, 3.7), (4.5, 4.0)])
def test_circle_clearance_is_zero_inside_and_on_the_boundary(point):
    assert circle_only(CIRCLE).clearance(np.array(point))[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(
    ("point", "expected"),
    [
        ((5.5, 4.0), 1.0),  # along +x
        ((4.0, 3.2), 0.3),  # along -y
        ((4.0 + 0.6 * 1.3, 4.0 + 0.8 * 1.3), 0.8),  # along the (3, 4) diagonal, 1.3 from the centre
    ],
)
def test_circle_clearance_outside(point, expected):
    assert circle_only(CIRCLE).clearance(np.array(point))[0] == pytest.approx(expected)


def test_clearance_is_the_distance_to_the_nearest_footprint():
    both = Footprints(rects=np.array([RECT]), circles=np.array([CIRCLE]))
    points = np.stack([rect_point(1.7, 0.0), np.array([5.5, 4.0]), np.array([4.0, 4.0])])
    assert both.clearance(points) == pytest.approx([0.7, 1.0, 0.0])


def test_clearance_returns_one_value_per_point():
    points = np.random.default_rng(0).uniform(0, 5, size=(37, 2))
    values = rect_only(RECT).clearance(points)
    assert values.shape == (37,)
    assert (values >= 0).all()


def test_clearance_without_obstacles_is_infinite():
    empty = Footprints(rects=np.zeros((0, 5)), circles=np.zeros((0, 3)))
    assert np.isinf(empty.clearance(np.array([[1.0, 1.0]]))).all()


# --- rect_corners and rects_overlap ------------------------------------------------------------


def test_rect_corners_of_a_rotated_rectangle():
    corners = rect_corners(0.0, 0.0, 1.0, 0.5, math.pi / 2)
    assert sorted(map(tuple, corners.round(12))) == sorted([(0.5, -1.0), (0.5, 1.0), (-0.5, 1.0), (-0.5, -1.0)])


SQUARE = np.array([0.0, 0.0, 1.0, 1.0, 0.0])


@pytest.mark.parametrize(
    ("other", "overlap"),
    [
        ((1.5, 0.5, 1.0, 1.0, 0.0), True),  # axis-aligned, partly overlapping
        ((0.0, 0.0, 0.2, 0.2, 0.3), True),  # contained
        ((3.0, 0.0, 1.0, 1.0, 0.0), False),  # axis-aligned, apart
        ((2.0, 0.0, 1.0, 1.0, 0.0), False),  # touching along an edge only
        ((1.5, 1.5, 1.0, 1.0, math.pi / 4), True),  # rotated, corner into the square
        ((1.9, 1.9, 1.0, 1.0, math.pi / 4), False),  # rotated: bounding boxes overlap, shapes do not
        ((0.0, 1.05, 2.0, 0.1, math.radians(10)), True),  # thin tilted plank clipping the top edge
        ((0.0, 1.3, 2.0, 0.1, math.radians(10)), False),  # same plank moved up: only the bounding boxes meet
    ],
)
def test_rects_overlap(other, overlap):
    other = np.array(other)
    assert rects_overlap(SQUARE, other) is overlap
    assert rects_overlap(other, SQUARE) is overlap


def test_rects_overlap_with_both_rotated():
    a = np.array([0.0, 0.0, 2.0, 0.2, math.pi / 4])  # a plank along the diagonal y = x
    b = np.array([0.0, 0.0, 2.0, 0.2, -math.pi / 4])  # crossing it along y = -x
    c = np.array([1.0, -1.0, 0.5, 0.2, math.pi / 4])  # parallel to a, 1.41 m off its axis
    assert rects_overlap(a, b)
    assert not rects_overlap(a, c)
    assert rects_overlap(b, c)


# --- ClearanceMap ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def living_room_map():
    layout = load_layout("living_room")
    footprints = layout.footprints(height=1.0)
    return footprints, ClearanceMap(footprints, layout.bounds, resolution=0.05)


def test_clearance_map_covers_the_bounds(living_room_map):
    _, cmap = living_room_map
    assert cmap.values.shape == (120, 140)  # 6 m x 7 m at 5 cm


def test_clearance_map_is_within_half_a_cell_diagonal_of_the_exact_value(living_room_map):
    footprints, cmap = living_room_map
    xmin, xmax, ymin, ymax = cmap.bounds
    points = np.random.default_rng(0).uniform([xmin, ymin], [xmax, ymax], size=(2000, 2))
    exact = footprints.clearance(points)
    approx = np.array([cmap.clearance_at(x, y) for x, y in points])
    tolerance = cmap.resolution * math.sqrt(2) / 2 + 1e-9
    assert np.abs(approx - exact).max() <= tolerance
    assert (approx > 0).any() and (approx == 0).any()  # the sample hits both free space and obstacles


def test_clearance_at_points_is_clearance_at_of_each_point_outside_the_bounds_too(living_room_map):
    cmap = living_room_map[1]
    xmin, xmax, ymin, ymax = cmap.bounds
    points = np.random.default_rng(1).uniform([xmin - 0.5, ymin - 0.5], [xmax + 0.5, ymax + 0.5], size=(500, 2))
    expected = [cmap.clearance_at(x, y) for x, y in points]
    np.testing.assert_array_equal(cmap.clearance_at_points(points), expected)
    assert (cmap.clearance_at_points(points) == 0).sum() > (np.array(expected) > 0).sum() * 0.05  # outside: 0


def test_with_values_shares_the_grid_and_refuses_another_shape(living_room_map):
    cmap = living_room_map[1]
    halved = cmap.with_values(cmap.values / 2)
    x, y = cmap.xs[37], cmap.ys[52]
    assert halved.clearance_at(x, y) == cmap.clearance_at(x, y) / 2 and halved.bounds == cmap.bounds
    with pytest.raises(ValueError, match=r"values must have the grid's shape \(120, 140\), got \(2, 2\)"):
        cmap.with_values(np.zeros((2, 2)))


def test_clearance_map_cell_holds_its_centre_value(living_room_map):
    footprints, cmap = living_room_map
    x, y = cmap.xs[37], cmap.ys[52]
    assert cmap.clearance_at(x, y) == pytest.approx(footprints.clearance(np.array([x, y]))[0])


@pytest.mark.parametrize("point", [(-0.2, 3.0), (7.01, 3.0), (3.0, -1.0), (3.0, 6.5)])
def test_clearance_map_is_zero_outside_the_bounds(living_room_map, point):
    assert living_room_map[1].clearance_at(*point) == 0.0


@pytest.mark.parametrize("point", [(-0.01, 3.0), (3.0, -0.04)])
def test_clearance_map_is_zero_just_below_the_lower_bounds(living_room_map, point):
    assert living_room_map[1].clearance_at(*point) == 0.0
