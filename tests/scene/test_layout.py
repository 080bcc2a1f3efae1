"""Tests of abn_torchrl.scene.layout: shipped layouts, validation errors, wall pieces and randomisation."""

from __future__ import annotations

import dataclasses
import math
from collections import Counter

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf

from abn_torchrl.config import CONF_DIR
from abn_torchrl.scene import Furniture, Layout, LayoutError, available_layouts, load_layout, parse_layout
from abn_torchrl.scene.geometry import rect_corners, rects_overlap
from abn_torchrl.scene.layout import DOOR_HEIGHT

HOME_LAYOUTS = [name for name in available_layouts() if name != "empty_room"]
ROBOT_HEIGHT = 1.0


def write_layout(tmp_path, data: dict, name: str = "bad.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def room(**extra) -> dict:
    """A minimal valid 5 m x 5 m layout, extended by ``extra`` top-level entries."""
    return {"name": "test_room", "size": [5.0, 5.0], **extra}


def door_wall_layout(doors=((2.0, 3.0),)) -> Layout:
    """A 5 m x 5 m room split along y = 2.5 by a wall running east from x = 0 with the given doors."""
    return parse_layout(room(walls=[{"start": [0.0, 2.5], "end": [5.0, 2.5], "doors": [list(d) for d in doors]}]))


def corners_inside(item: Furniture, size: tuple[float, float]) -> bool:
    corners = rect_corners(*item.rect)
    eps = 1e-9
    return bool(
        (corners[:, 0] >= -eps).all()
        and (corners[:, 0] <= size[0] + eps).all()
        and (corners[:, 1] >= -eps).all()
        and (corners[:, 1] <= size[1] + eps).all()
    )


def solid_wall_rects(layout: Layout) -> list[np.ndarray]:
    return [np.asarray(box.rect) for box in layout.wall_boxes() if box.z0 == 0.0]


# --- shipped layouts ---------------------------------------------------------------------------


def test_shipped_layouts_include_empty_room_and_the_seen_and_unseen_homes():
    assert "empty_room" in available_layouts()
    homes = OmegaConf.load(CONF_DIR / "homes" / "default.yaml")
    assert sorted(HOME_LAYOUTS) == sorted([*homes.seen, *homes.unseen]) and not set(homes.seen) & set(homes.unseen)


@pytest.mark.parametrize("name", available_layouts())
def test_every_shipped_layout_loads(name):
    layout = load_layout(name)
    assert isinstance(layout, Layout)
    assert layout.name == name
    assert layout.wall_height > DOOR_HEIGHT


@pytest.mark.parametrize("name", HOME_LAYOUTS)
def test_home_layouts_are_at_least_six_by_six_metres(name):
    sx, sy = load_layout(name).size
    assert sx >= 6.0 and sy >= 6.0


def test_home_layouts_together_use_at_least_eight_furniture_kinds():
    kinds = {item.kind for name in HOME_LAYOUTS for item in load_layout(name).furniture}
    assert len(kinds) >= 8, kinds


@pytest.mark.parametrize("name", available_layouts())
def test_every_furniture_item_lies_inside_the_room(name):
    layout = load_layout(name)
    for item in layout.furniture:
        assert corners_inside(item, layout.size), f"{item.kind} at {item.position} leaves the room"


@pytest.mark.parametrize("name", HOME_LAYOUTS)
def test_shipped_furniture_overlaps_no_wall_and_no_other_item(name):
    layout = load_layout(name)
    walls = solid_wall_rects(layout)
    items = layout.furniture
    for i, item in enumerate(items):
        assert not any(rects_overlap(item.rect, wall) for wall in walls), item
        assert not any(rects_overlap(item.rect, other.rect) for other in items[i + 1 :]), item


def test_load_layout_accepts_a_yaml_path(tmp_path):
    path = write_layout(tmp_path, room(furniture=[{"kind": "plant", "position": [1, 1], "size": [0.4, 0.4, 1]}]))
    layout = load_layout(path)
    assert layout.size == (5.0, 5.0)
    assert [item.kind for item in layout.furniture] == ["plant"]
    assert layout.source == str(path)


def test_start_and_goal_are_parsed_with_yaw_in_degrees():
    layout = parse_layout(room(start=[1.0, 2.0, 90.0], goal=[4.0, 3.0]))
    assert layout.start == pytest.approx((1.0, 2.0, math.pi / 2))
    assert layout.goal == (4.0, 3.0)


# --- validation errors -------------------------------------------------------------------------


def test_item_outside_the_room_is_rejected(tmp_path):
    path = write_layout(tmp_path, room(furniture=[{"kind": "sofa", "position": [4.8, 2.0], "size": [2, 0.9, 0.8]}]))
    with pytest.raises(LayoutError, match=r"furniture\[0\] \(sofa\).*outside the room") as err:
        load_layout(path)
    assert str(path) in str(err.value)


def test_item_rotated_out_of_the_room_is_rejected(tmp_path):
    # fits axis-aligned (x in [0.1, 2.1]) but not when turned 90 degrees (y in [-0.5, 1.5])
    item = {"kind": "table", "position": [1.1, 0.5], "yaw_deg": 90, "size": [2.0, 0.4, 0.7]}
    with pytest.raises(LayoutError, match=r"furniture\[0\] \(table\).*outside the room"):
        load_layout(write_layout(tmp_path, room(furniture=[item])))


def test_unknown_furniture_kind_is_rejected_listing_known_kinds(tmp_path):
    path = write_layout(tmp_path, room(furniture=[{"kind": "piano", "position": [2, 2], "size": [1, 1, 1]}]))
    with pytest.raises(LayoutError, match=r"furniture\[0\] has unknown kind 'piano'") as err:
        load_layout(path)
    assert "sofa" in str(err.value)


def test_start_inside_furniture_is_rejected(tmp_path):
    data = room(furniture=[{"kind": "cabinet", "position": [2, 2], "size": [1, 1, 0.9]}], start=[2.2, 2.1, 0])
    with pytest.raises(LayoutError, match=r"start \(2\.2, 2\.1\) lies inside furniture"):
        load_layout(write_layout(tmp_path, data))


def test_goal_inside_furniture_is_rejected(tmp_path):
    data = room(furniture=[{"kind": "plant", "position": [3, 3], "size": [0.6, 0.6, 1]}], goal=[3.0, 3.1])
    with pytest.raises(LayoutError, match=r"goal \(3\.0, 3\.1\) lies inside furniture"):
        load_layout(write_layout(tmp_path, data))


def test_goal_outside_the_room_is_rejected(tmp_path):
    with pytest.raises(LayoutError, match=r"goal \(6\.0, 1\.0\) lies outside the room"):
        load_layout(write_layout(tmp_path, room(goal=[6.0, 1.0])))


def test_start_without_yaw_is_rejected(tmp_path):
    with pytest.raises(LayoutError, match=r"'start' must have 3 numbers"):
        load_layout(write_layout(tmp_path, room(start=[1.0, 1.0])))


def test_start_in_a_doorway_is_accepted():
    data = room(walls=[{"start": [0, 2.5], "end": [5, 2.5], "doors": [[2.0, 3.0]]}], start=[2.5, 2.5, 90])
    assert parse_layout(data).start[:2] == (2.5, 2.5)


@pytest.mark.parametrize("size", [[1.0, 0.0, 0.5], [1.0, 0.5, -0.2]])
def test_non_positive_furniture_size_is_rejected(tmp_path, size):
    path = write_layout(tmp_path, room(furniture=[{"kind": "desk", "position": [2, 2], "size": size}]))
    with pytest.raises(LayoutError, match=r"furniture\[0\] \(desk\) size must be three positive numbers"):
        load_layout(path)


@pytest.mark.parametrize("size", [[5.0, 0.0], [-3.0, 4.0]])
def test_non_positive_room_size_is_rejected(tmp_path, size):
    with pytest.raises(LayoutError, match=r"'size' must be two positive numbers"):
        load_layout(write_layout(tmp_path, {"size": size}))


def test_non_positive_wall_thickness_is_rejected(tmp_path):
    with pytest.raises(LayoutError, match=r"'wall_height' and 'wall_thickness' must be positive"):
        load_layout(write_layout(tmp_path, room(wall_thickness=0.0)))


@pytest.mark.parametrize("door", [[4.5, 5.5], [-0.5, 1.0], [2.0, 1.0]])
def test_door_outside_the_wall_length_is_rejected(tmp_path, door):
    data = room(walls=[{"start": [0, 2.5], "end": [5, 2.5], "doors": [door]}])
    with pytest.raises(LayoutError, match=r"walls\[0\] door .* is not within the wall's length 5\.00"):
        load_layout(write_layout(tmp_path, data))


def test_wall_leaving_the_room_is_rejected(tmp_path):
    data = room(walls=[{"start": [0, 2.5], "end": [6, 2.5]}])
    with pytest.raises(LayoutError, match=r"walls\[0\] .* is not a segment inside the room"):
        load_layout(write_layout(tmp_path, data))


def test_unknown_top_level_key_is_rejected(tmp_path):
    with pytest.raises(LayoutError, match=r"unknown keys \['lights'\]"):
        load_layout(write_layout(tmp_path, room(lights=[1, 2])))


def test_non_mapping_file_is_rejected(tmp_path):
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(LayoutError, match="expected a mapping at the top level"):
        load_layout(path)


def test_unknown_layout_name_lists_the_shipped_layouts():
    with pytest.raises(LayoutError, match="unknown layout 'castle'") as err:
        load_layout("castle")
    for name in available_layouts():
        assert name in str(err.value)


def test_missing_layout_file_is_reported(tmp_path):
    with pytest.raises(LayoutError, match="does not exist"):
        load_layout(tmp_path / "nowhere.yaml")


def test_furniture_without_position_gives_a_layout_error(tmp_path):
    path = write_layout(tmp_path, room(furniture=[{"kind": "sofa", "size": [1, 1, 1]}]))
    with pytest.raises(LayoutError, match=r"furniture\[0\].*position"):
        load_layout(path)


# --- wall pieces -------------------------------------------------------------------------------


def test_wall_with_a_door_splits_into_two_solid_pieces_and_a_lintel():
    layout = door_wall_layout()
    interior = layout.wall_boxes()[4:]  # the first four are the outer walls
    solid = [box for box in interior if box.z0 == 0.0]
    lintels = [box for box in interior if box.z0 > 0.0]
    assert len(solid) == 2 and len(lintels) == 1
    # pieces [0, 2] and [3, 5] along the wall, the lintel over [2, 3]
    assert sorted((box.rect[0], box.rect[2]) for box in solid) == [pytest.approx((1.0, 1.0)), pytest.approx((4.0, 1.0))]
    assert all(box.z1 == layout.wall_height for box in interior)
    lintel = lintels[0]
    assert lintel.rect[:4] == pytest.approx((2.5, 2.5, 0.5, layout.wall_thickness / 2))
    assert lintel.z0 == DOOR_HEIGHT and lintel.z1 == layout.wall_height


def test_door_at_the_wall_start_leaves_one_solid_piece():
    interior = door_wall_layout(doors=[(0.0, 1.0)]).wall_boxes()[4:]
    solid = [box for box in interior if box.z0 == 0.0]
    assert len(solid) == 1
    assert solid[0].rect[:3] == pytest.approx((3.0, 2.5, 2.0))


def test_vertical_wall_pieces_are_rotated_along_the_wall():
    layout = parse_layout(room(walls=[{"start": [2.0, 0.0], "end": [2.0, 5.0], "doors": [[1.0, 2.0]]}]))
    pieces = layout.wall_boxes()[4:]
    assert all(box.rect[4] == pytest.approx(math.pi / 2) for box in pieces)
    footprints = layout.footprints(ROBOT_HEIGHT)
    assert footprints.clearance(np.array([2.0, 0.5]))[0] == 0.0  # solid piece below the door
    assert footprints.clearance(np.array([2.0, 1.5]))[0] == pytest.approx(0.5)  # door middle
    assert footprints.clearance(np.array([2.6, 4.0]))[0] == pytest.approx(0.6 - layout.wall_thickness / 2)


def test_footprints_at_robot_height_exclude_the_lintel():
    layout = door_wall_layout()
    low, high = layout.footprints(ROBOT_HEIGHT), layout.footprints(np.inf)
    assert len(low.rects) == 6  # 4 outer walls + 2 solid pieces
    assert len(high.rects) == 7  # ... + the lintel
    door_middle = np.array([2.5, 2.5])
    assert high.clearance(door_middle)[0] == 0.0


def test_door_gap_is_free_at_robot_height():
    layout = door_wall_layout()
    assert layout.footprints(ROBOT_HEIGHT).clearance(np.array([2.5, 2.5]))[0] == pytest.approx(0.5)


@pytest.mark.parametrize("name", [name for name in available_layouts() if load_layout(name).walls])
def test_shipped_doors_are_free_at_their_middle(name):
    layout = load_layout(name)
    footprints = layout.footprints(ROBOT_HEIGHT)
    for wall in layout.walls:
        direction = np.subtract(wall.end, wall.start) / wall.length
        for a, b in wall.doors:
            middle = np.asarray(wall.start) + direction * (a + b) / 2
            clearance = footprints.clearance(middle)[0]
            assert 0.0 < clearance <= (b - a) / 2 + 1e-9, (wall, (a, b))


def test_furniture_footprints_follow_item_pose():
    # a cabinet is one solid box: its footprint is the item's bounding rectangle
    item = {"kind": "cabinet", "position": [2.0, 3.0], "yaw_deg": 90, "size": [1.0, 0.4, 0.9]}
    footprints = parse_layout(room(furniture=[item])).footprints(ROBOT_HEIGHT)
    assert footprints.clearance(np.array([2.0, 3.45]))[0] == 0.0  # inside along the rotated length
    # 0.5 m from the centre to a long side 0.2 m out; the handle sticks out on the other side
    assert footprints.clearance(np.array([2.5, 3.0]))[0] == pytest.approx(0.3)


def test_footprints_skip_parts_above_the_height():
    # the lamp shade (r = 0.3) hangs from 1.3 m; the stem and base (r <= 0.18) stand on the floor
    item = {"kind": "lamp", "position": [2.0, 2.0], "size": [0.6, 0.6, 1.6]}
    layout = parse_layout(room(furniture=[item]))
    point = np.array([2.25, 2.0])
    assert layout.footprints(1.0).clearance(point)[0] > 0.0
    assert layout.footprints(2.0).clearance(point)[0] == 0.0


# --- randomisation -----------------------------------------------------------------------------


def randomize(layout: Layout, seed: int, jitter_m: float = 0.3, jitter_deg: float = 20.0, swap_prob: float = 0.0):
    return layout.randomized(np.random.default_rng(seed), jitter_m, math.radians(jitter_deg), swap_prob)


def assert_valid_home(layout: Layout) -> None:
    walls = solid_wall_rects(layout)
    items = layout.furniture
    for i, item in enumerate(items):
        assert corners_inside(item, layout.size), f"{item.kind} at {item.position} leaves the room"
        assert not any(rects_overlap(item.rect, wall) for wall in walls), f"{item.kind} overlaps a wall"
        for other in items[i + 1 :]:
            assert not rects_overlap(item.rect, other.rect), f"{item.kind} overlaps {other.kind}"


@pytest.mark.parametrize("name", HOME_LAYOUTS)
def test_randomized_with_same_seed_is_reproducible(name):
    layout = load_layout(name)
    assert randomize(layout, seed=3, swap_prob=0.5) == randomize(layout, seed=3, swap_prob=0.5)


@pytest.mark.parametrize("name", HOME_LAYOUTS)
def test_randomized_with_different_seeds_differs(name):
    layout = load_layout(name)
    assert randomize(layout, seed=1) != randomize(layout, seed=2)


@pytest.mark.parametrize("name", HOME_LAYOUTS)
def test_randomized_moves_some_furniture_and_keeps_everything_else(name):
    layout = load_layout(name)
    jittered = randomize(layout, seed=0)
    moved = sum(a != b for a, b in zip(jittered.furniture, layout.furniture, strict=True))
    assert moved > 0
    assert [item.kind for item in jittered.furniture] == [item.kind for item in layout.furniture]
    assert [item.size for item in jittered.furniture] == [item.size for item in layout.furniture]
    assert dataclasses.replace(jittered, furniture=layout.furniture) == layout


@pytest.mark.parametrize("name", HOME_LAYOUTS)
@pytest.mark.parametrize("seed", range(8))
def test_jittered_items_stay_inside_and_overlap_nothing(name, seed):
    assert_valid_home(randomize(load_layout(name), seed, jitter_m=0.4, jitter_deg=30.0))


@pytest.mark.parametrize("name", HOME_LAYOUTS)
def test_zero_jitter_and_zero_swap_returns_an_equal_layout(name):
    layout = load_layout(name)
    assert randomize(layout, seed=5, jitter_m=0.0, jitter_deg=0.0, swap_prob=0.0) == layout


def test_swap_exchanges_poses_between_items_of_the_same_kind():
    layout = load_layout("living_dining")
    swapped = randomize(layout, seed=0, jitter_m=0.0, jitter_deg=0.0, swap_prob=1.0)
    assert swapped != layout
    poses = Counter((item.kind, item.position, item.yaw) for item in layout.furniture)
    assert Counter((item.kind, item.position, item.yaw) for item in swapped.furniture) == poses
    assert_valid_home(swapped)


@pytest.mark.parametrize("jitter_m", [0.0, 0.2])
def test_swapped_items_overlap_nothing(jitter_m):
    assert_valid_home(randomize(load_layout("bedroom_corridor"), seed=0, jitter_m=jitter_m, swap_prob=1.0))
