"""Tests of abn_torchrl.scene.renderer with real SAPIEN rendering (CPU, lavapipe) at 21 x 21 pixels.

The first render in a process compiles the pipelines (the renderer module then holds the render
device, so later renderers and renders take milliseconds). The renderers are module-scoped and every test
loads the layout it needs. The image side is odd so the centre pixel lies on the optical axis.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import sapien

from abn_torchrl.scene import FLOOR, FURNITURE, SENSORS, WALL, CameraConfig, HomeRenderer, load_layout, parse_layout
from abn_torchrl.scene import renderer as renderer_module
from abn_torchrl.scene.appearance import REAL, SIM

SIZE = 21
CENTRE = SIZE // 2
CAMERA = CameraConfig(image_size=SIZE)
PITCH = math.radians(CAMERA.pitch_deg)

# living_room: cabinet at (0.35, 4.8) turned -90 deg, its front face at x = 0.6, 0.9 m tall
CABINET_VIEW = (1.6, 4.8, math.pi)
CABINET_DISTANCE = 1.0


@pytest.fixture(scope="module")
def sim():
    return HomeRenderer(CAMERA, SIM)


@pytest.fixture(scope="module")
def real():
    # the only second renderer: sim and real looks must be compared at the same pose
    return HomeRenderer(CAMERA, REAL)


@pytest.fixture(scope="module")
def empty_room():
    return load_layout("empty_room")


@pytest.fixture(scope="module")
def living_room():
    return load_layout("living_room")


def wall_depth(horizontal_distance: float) -> float:
    """Depth along the optical axis where the centre ray meets a vertical wall ``horizontal_distance`` ahead."""
    assert horizontal_distance * math.tan(PITCH) < CAMERA.height, "the centre ray would hit the floor first"
    return horizontal_distance / math.cos(PITCH)


def floor_depth() -> float:
    """Depth along the optical axis where the centre ray meets the floor."""
    return CAMERA.height / math.sin(PITCH)


def centre(image: np.ndarray):
    return image[..., CENTRE, CENTRE]


# --- outputs -----------------------------------------------------------------------------------


def test_render_returns_every_sensor_with_its_shape_and_dtype(sim, empty_room):
    sim.load(empty_room)
    out = sim.render((2.5, 2.5, 0.0), SENSORS)
    assert set(out) == {"rgb", "depth", "semantic"}
    assert out["rgb"].shape == (SIZE, SIZE, 3) and out["rgb"].dtype == np.uint8
    assert out["depth"].shape == (1, SIZE, SIZE) and out["depth"].dtype == np.float32
    assert out["semantic"].shape == (SIZE, SIZE) and out["semantic"].dtype == np.uint8


@pytest.mark.parametrize("sensors", [("rgb",), ("depth",), ("semantic",), ("rgb", "semantic"), ("depth", "semantic")])
def test_render_returns_only_the_requested_sensors(sim, empty_room, sensors):
    sim.load(empty_room)
    assert set(sim.render((2.5, 2.5, 0.0), sensors)) == set(sensors)


def test_semantic_classes_are_floor_wall_and_furniture(sim, living_room):
    sim.load(living_room)
    semantic = sim.render(CABINET_VIEW, ("semantic",))["semantic"]
    assert set(np.unique(semantic)) == {FLOOR, WALL, FURNITURE}


def test_rgb_is_not_blank(sim, living_room):
    sim.load(living_room)
    rgb = sim.render(CABINET_VIEW, ("rgb",))["rgb"]
    assert rgb.std() > 5
    assert 20 < rgb.mean() < 235


def test_depth_is_positive_and_within_the_far_plane(sim, living_room):
    sim.load(living_room)
    depth = sim.render((3.5, 3.0, 0.5), ("depth",))["depth"]
    assert (depth > CAMERA.near).all() and (depth <= CAMERA.far).all()


# --- geometry seen by the camera ---------------------------------------------------------------


# (pose, horizontal distance to the wall's inner face); south and north show the boxes' local y faces
WALL_VIEWS = [
    ((4.0, 2.5, 0.0), 1.0),  # east wall, inner face at x = 5
    ((1.2, 3.0, math.pi), 1.2),  # west wall, x = 0
    ((2.5, 0.7, -math.pi / 2), 0.7),  # south wall, y = 0
    ((2.0, 3.6, math.pi / 2), 1.4),  # north wall, y = 5
]
WALL_IDS = ["east", "west", "south", "north"]


@pytest.mark.parametrize(("pose", "distance"), WALL_VIEWS, ids=WALL_IDS)
def test_centre_pixel_sees_a_close_wall(sim, empty_room, pose, distance):
    sim.load(empty_room)
    assert centre(sim.render(pose, ("semantic",))["semantic"]) == WALL


@pytest.mark.parametrize(("pose", "distance"), WALL_VIEWS, ids=WALL_IDS)
def test_close_wall_depth_is_the_distance_along_the_optical_axis(sim, empty_room, pose, distance):
    sim.load(empty_room)
    depth = sim.render(pose, ("depth",))["depth"][0]
    assert centre(depth) == pytest.approx(wall_depth(distance), abs=0.03)
    # a wall faced squarely is at the same depth across each image row
    assert depth[CENTRE] == pytest.approx(np.full(SIZE, centre(depth)), abs=0.01)


def test_bottom_rows_see_open_floor(sim, empty_room):
    sim.load(empty_room)
    out = sim.render((2.5, 2.5, 0.3), ("depth", "semantic"))
    assert (out["semantic"][-3:] == FLOOR).all()
    # the centre ray meets the floor 1.93 m ahead, short of the wall 2.6 m away along the heading
    assert centre(out["semantic"]) == FLOOR
    assert centre(out["depth"][0]) == pytest.approx(floor_depth(), abs=0.03)


def test_top_rows_see_wall_and_bottom_rows_floor_in_front_of_a_wall(sim, empty_room):
    sim.load(empty_room)
    semantic = sim.render((4.0, 2.5, 0.0), ("semantic",))["semantic"]
    assert (semantic[:3] == WALL).all()
    assert (semantic[-3:] == FLOOR).all()


def test_centre_pixel_sees_furniture_in_a_shipped_layout(sim, living_room):
    sim.load(living_room)
    assert centre(sim.render(CABINET_VIEW, ("semantic",))["semantic"]) == FURNITURE


def cabinet_room(yaw_deg: float):
    """An empty 5 m room with a 1 m cube cabinet at its centre: faces at x = 2 and x = 3.

    Seen from (1, 2.5) facing +x, the centre ray meets the front face 0.43 m up; without the front
    face it would reach the floor at x = 2.93, inside the cabinet.
    """
    item = {"kind": "cabinet", "position": [2.5, 2.5], "yaw_deg": yaw_deg, "size": [1.0, 1.0, 1.0]}
    return parse_layout({"name": f"cabinet_{yaw_deg}", "size": [5.0, 5.0], "furniture": [item]})


@pytest.mark.parametrize("yaw_deg", [pytest.param(0, id="local_x_face"), pytest.param(90, id="local_y_face")])
def test_centre_pixel_sees_a_furniture_face(sim, yaw_deg):
    sim.load(cabinet_room(yaw_deg))
    assert centre(sim.render((1.0, 2.5, 0.0), ("semantic",))["semantic"]) == FURNITURE


@pytest.mark.parametrize("yaw_deg", [pytest.param(0, id="local_x_face"), pytest.param(90, id="local_y_face")])
def test_furniture_depth_is_the_distance_along_the_optical_axis(sim, yaw_deg):
    sim.load(cabinet_room(yaw_deg))
    depth = sim.render((1.0, 2.5, 0.0), ("depth",))["depth"][0]
    assert centre(depth) == pytest.approx(wall_depth(1.0), abs=0.03)


def test_camera_sees_through_a_door_gap_but_not_through_the_wall(sim):
    # a wall along y = 2.5 with a door from x = 2 to x = 3
    layout = parse_layout(
        {"name": "door", "size": [5.0, 5.0], "walls": [{"start": [0, 2.5], "end": [5, 2.5], "doors": [[2.0, 3.0]]}]}
    )
    sim.load(layout)
    at_wall = sim.render((1.0, 1.5, math.pi / 2), ("depth", "semantic"))
    assert centre(at_wall["semantic"]) == WALL
    assert centre(at_wall["depth"][0]) < 1.3
    at_door = sim.render((2.5, 1.5, math.pi / 2), ("depth", "semantic"))
    assert centre(at_door["semantic"]) == FLOOR  # the floor 1.93 m ahead, beyond the wall
    assert centre(at_door["depth"][0]) == pytest.approx(floor_depth(), abs=0.03)
    assert (at_door["semantic"][:2] == WALL).all()  # the lintel and the wall above the door


# --- determinism and appearances ---------------------------------------------------------------


def test_same_pose_twice_gives_identical_sim_images(sim, living_room):
    sim.load(living_room)
    first = sim.render((3.5, 3.0, 0.5), SENSORS)
    sim.render((1.0, 1.0, 2.0), SENSORS)
    second = sim.render((3.5, 3.0, 0.5), SENSORS)
    for key in SENSORS:
        np.testing.assert_array_equal(first[key], second[key], err_msg=key)


def test_the_camera_shader_renders_what_sapiens_minimal_shader_renders(sim, real, living_room, monkeypatch):
    """The shipped pack drops SAPIEN's BRDF lookup table (seconds per process); the table weights only the
    black environment map's reflections, so both appearances' pictures stay bit-identical."""
    monkeypatch.setattr(renderer_module, "CAMERA_SHADERS", Path(sapien.__file__).parent / "vulkan_shader" / "minimal")
    poses = [(3.5, 3.0, 0.5), CABINET_VIEW, (5.0, 1.5, -2.0)]
    for ours, appearance in ((sim, SIM), (real, REAL)):
        sapiens = HomeRenderer(CAMERA, appearance)
        for renderer in (ours, sapiens):
            renderer.load(living_room)
        for pose in poses:
            expected = sapiens.render(pose, SENSORS, np.random.default_rng(0))
            got = ours.render(pose, SENSORS, np.random.default_rng(0))
            for key in SENSORS:
                np.testing.assert_array_equal(got[key], expected[key], err_msg=f"{appearance.name} {key} at {pose}")


def test_the_renderer_draws_with_the_configured_shader_pack(sim, living_room, tmp_path, monkeypatch):
    """What makes the comparison above meaningful: a renderer made after CAMERA_SHADERS changes uses the new pack."""
    shutil.copytree(renderer_module.CAMERA_SHADERS.parent, tmp_path, dirs_exist_ok=True)
    composite = tmp_path / "camera" / "composite0.frag"
    composite.write_text(composite.read_text().replace("outColor.rgb = mix(", "outColor.rgb = 1.0 - mix("))
    monkeypatch.setattr(renderer_module, "CAMERA_SHADERS", tmp_path / "camera")
    inverted = HomeRenderer(CAMERA, SIM)
    for renderer in (sim, inverted):
        renderer.load(living_room)
    ours, theirs = (r.render(CABINET_VIEW, ("rgb", "semantic")) for r in (sim, inverted))
    np.testing.assert_array_equal(theirs["semantic"], ours["semantic"])
    assert np.abs(theirs["rgb"].astype(int) + ours["rgb"] - 255).max() <= 1  # the colours, inverted


def test_real_rgb_differs_from_sim_but_semantic_is_identical(sim, real, living_room):
    sim.load(living_room)
    real.load(living_room)
    for pose in [(3.5, 3.0, 0.5), CABINET_VIEW]:
        sim_out = sim.render(pose, SENSORS)
        real_out = real.render(pose, SENSORS, np.random.default_rng(0))
        difference = np.abs(sim_out["rgb"].astype(np.int16) - real_out["rgb"].astype(np.int16)).mean()
        assert difference > 10, difference
        np.testing.assert_array_equal(sim_out["semantic"], real_out["semantic"])


def test_real_depth_is_noisy_around_the_sim_depth(sim, real, empty_room):
    sim.load(empty_room)
    real.load(empty_room)
    pose = (4.0, 2.5, 0.0)
    sim_depth = sim.render(pose, ("depth",))["depth"]
    real_depth = real.render(pose, ("depth",), np.random.default_rng(0))["depth"]
    assert not np.array_equal(sim_depth, real_depth)
    valid = real_depth > 0  # dropped pixels read 0
    assert valid.mean() > 0.8
    assert np.abs(real_depth[valid] - sim_depth[valid]).max() < 0.1


def test_real_camera_noise_is_reproducible_with_a_fixed_seed(real, living_room):
    real.load(living_room)
    pose = (3.5, 3.0, 0.5)
    first = real.render(pose, ("rgb", "depth"), np.random.default_rng(7))
    second = real.render(pose, ("rgb", "depth"), np.random.default_rng(7))
    other = real.render(pose, ("rgb", "depth"), np.random.default_rng(8))
    np.testing.assert_array_equal(first["rgb"], second["rgb"])
    np.testing.assert_array_equal(first["depth"], second["depth"])
    assert not np.array_equal(first["rgb"], other["rgb"])


# --- switching layouts -------------------------------------------------------------------------


def test_loading_another_layout_replaces_the_scene(sim, empty_room, living_room):
    sim.load(living_room)
    assert centre(sim.render(CABINET_VIEW, ("semantic",))["semantic"]) == FURNITURE
    sim.load(empty_room)
    semantic = sim.render(CABINET_VIEW, ("semantic",))["semantic"]
    assert centre(semantic) == WALL  # the west wall of the empty room, 1.6 m away
    assert FURNITURE not in semantic
    sim.load(living_room)
    assert centre(sim.render(CABINET_VIEW, ("semantic",))["semantic"]) == FURNITURE


def test_loaded_layout_depth_matches_after_switching(sim, empty_room, living_room):
    sim.load(living_room)
    sim.load(empty_room)
    depth = sim.render((4.0, 2.5, 0.0), ("depth",))["depth"]
    assert centre(depth[0]) == pytest.approx(wall_depth(1.0), abs=0.03)


def test_reloading_the_same_layout_is_a_no_op(sim, living_room):
    sim.load(living_room)
    before = [entity.per_scene_id for entity in sim.scene.entities]
    image = sim.render(CABINET_VIEW, SENSORS)
    sim.load(load_layout("living_room"))  # an equal layout read again from disk
    assert [entity.per_scene_id for entity in sim.scene.entities] == before
    assert sim.layout is living_room
    again = sim.render(CABINET_VIEW, SENSORS)
    for key in SENSORS:
        np.testing.assert_array_equal(image[key], again[key], err_msg=key)
