"""ObstacleMemory and env.obstacle_memory: a range scan of what the camera's earlier views hit."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from torchrl.envs import check_env_specs

from abn_torchrl.config import ConfigError
from abn_torchrl.envs import make_env
from abn_torchrl.envs.counterfactual import counterfactual_observation
from abn_torchrl.envs.gym_env import HomeNavGymEnv
from abn_torchrl.envs.obstacle_memory import ObstacleMemory
from abn_torchrl.scene.geometry import Footprints

CFG = {"input": "semantic", "layout": ["living_room", "living_dining"], "image_size": 32, "camera_fov_deg": 120,
       "planner_iterations": 300, "obstacle_memory": 16}  # fmt: skip
RANGE_M = 2.0  # env.obstacle_memory_range's default


def test_the_scan_holds_the_nearest_obstacle_point_per_bearing():
    memory = ObstacleMemory(bins=4, range_m=2.0, cell_m=0.01)
    memory.reset((5.0, 5.0))
    robot = np.array([2.5, 2.5])
    at = {45: [1.0], -45: [1.0, 1.5], -135: [0.5]}  # bearing (deg, positive left of +x) -> distances of points
    memory.add(np.array([[*(robot + d * np.array([math.cos(math.radians(b)), math.sin(math.radians(b))])), 0.5]
                         for b, distances in at.items() for d in distances]))  # fmt: skip
    # bins from behind: [-180, -90), [-90, 0), [0, 90), [90, 180); nearness 1 - d / 2
    np.testing.assert_allclose(memory.scan((*robot, 0.0)), [0.75, 0.5, 0.5, 0.0], atol=0.01)
    turned = memory.scan((*robot, math.pi / 2))  # facing +y, every point is 90 deg further right
    np.testing.assert_allclose(turned, [0.5, 0.5, 0.0, 0.75], atol=0.01)


def test_the_floor_what_is_above_the_robot_and_what_is_out_of_range_are_not_obstacles():
    memory = ObstacleMemory(bins=8, range_m=1.0, cell_m=0.05, max_height=1.0)
    memory.reset((4.0, 4.0))
    memory.add(np.array([[2.5, 2.0, 0.0], [2.5, 2.0, 1.8], [3.5, 2.0, 0.5], [9.0, 2.0, 0.5], [-1.0, 2.0, 0.5]]))
    assert not memory.scan((2.0, 2.0, 0.0)).any()
    memory.add(np.array([[2.5, 2.0, 0.5]]))
    assert memory.scan((2.0, 2.0, 0.0)).max() == pytest.approx(1 - 0.525 / 1.0, abs=0.03)
    memory.reset((4.0, 4.0))
    assert not memory.scan((2.0, 2.0, 0.0)).any()


def test_the_map_marks_the_cells_its_footprints_touch_and_no_others():
    box = Footprints(rects=np.array([[3.0, 2.0, 0.5, 0.25, 0.0]]), circles=np.zeros((0, 3)))  # x 2.5-3.5, y 1.75-2.25
    memory = ObstacleMemory(bins=8, range_m=2.0, cell_m=0.05)
    memory.reset((5.0, 4.0))
    memory.add_map(box.clearance)
    xs, ys = np.nonzero(memory.grid)
    extent = np.array([xs.min(), xs.max() + 1, ys.min(), ys.max() + 1]) * 0.05  # the marked cells' outline (m)
    np.testing.assert_allclose(extent, [2.45, 3.55, 1.70, 2.30])  # the box's edges lie on cell borders
    assert memory.grid.sum() == 20 * 10 + 2 * (20 + 10)  # its 20 x 10 cells and those sharing an edge with them
    ahead = memory.scan((2.0, 2.0, 0.0))  # the box's near side 0.5 m ahead: nearness 1 - 0.5 / 2
    assert ahead[4] == pytest.approx(0.75, abs=0.03) and ahead[[0, 1, 2, 5, 6, 7]].max() == 0.0


def test_the_map_marks_the_room_walls_outside_the_grid_along_their_inner_faces():
    wall = Footprints(rects=np.array([[2.5, -0.05, 2.6, 0.05, 0.0]]), circles=np.zeros((0, 3)))  # y -0.1-0, the room's
    memory = ObstacleMemory(bins=8, range_m=2.0, cell_m=0.05)
    memory.reset((5.0, 4.0))
    memory.add_map(wall.clearance)
    assert memory.grid[:, 0].all() and memory.grid[:, 1:].sum() == 0  # the row of cells along the face
    facing = memory.scan((2.0, 0.5, -np.pi / 2))  # the face 0.5 m ahead, the first row's centres 0.475 m
    assert facing[4] == pytest.approx(1 - 0.475 / 2.0, abs=1e-3)  # the nearest centre 2.5 cm to the side


def test_bad_memory_sizes_are_errors():
    for bad in (0, -1, 2.5):
        with pytest.raises(ValueError, match="bins"):
            ObstacleMemory(bins=bad, range_m=1.0)
    with pytest.raises(ValueError, match="range_m"):
        ObstacleMemory(bins=4, range_m=0.0)


def test_after_a_full_turn_the_scan_remembers_the_nearest_obstacle_and_never_the_current_view():
    env = make_env(CFG, seed=0)
    check_env_specs(env, seed=0)
    core = env.base_env.core
    for _ in range(4):
        td = env.reset()
        assert not td["obstacle_scan"].any()  # walls are in view, but the scan holds earlier views only
        torch.testing.assert_close(td["subgoal_features"][2:], td["obstacle_scan"])
        for _ in range(16):  # 16 x 22.5 deg: every bearing has been in view
            td = env.step(td.set("action", torch.tensor(1)))["next"]
        x, y, _ = core.pose
        clearance = float(core.episode.world.clearance(np.array([[x, y]]))[0])
        remembered = RANGE_M * (1 - float(td["obstacle_scan"].max()))
        assert remembered == pytest.approx(clearance, abs=0.1)


@pytest.mark.parametrize("sensors", ["semantic", "blind"])
def test_with_the_map_the_first_scan_holds_the_planners_map_and_the_camera_adds_the_clutter(sensors):
    env = make_env(CFG | {"input": sensors, "obstacle_memory_map": True}, seed=0)
    core = env.base_env.core
    for _ in range(3):
        td = env.reset()
        home, world = core.episode.home, core.episode.world
        x, y, _ = core.pose
        to_map = float(home.clearance(np.array([[x, y]]))[0])
        first = RANGE_M * (1 - float(td["obstacle_scan"].max()))
        assert first == pytest.approx(min(to_map, RANGE_M), abs=0.1)  # the map, before any view
        for _ in range(16):  # a full turn: every bearing in view
            td = env.step(td.set("action", torch.tensor(1)))["next"]
        to_anything = float(world.clearance(np.array([[x, y]]))[0])  # clutter included
        remembered = RANGE_M * (1 - float(td["obstacle_scan"].max()))
        expected = to_anything if sensors == "semantic" else to_map  # blind: the map alone, never the clutter
        assert remembered == pytest.approx(min(expected, RANGE_M), abs=0.1)


def test_a_counterfactual_render_keeps_the_memory_of_the_earlier_views():
    env = make_env(CFG, seed=3)
    td = env.rollout(6, policy=lambda td: td.set("action", torch.tensor(2)), break_when_any_done=False)[-1]["next"]
    assert td["obstacle_scan"].any()
    counterfactual = counterfactual_observation(env, td.clone())
    torch.testing.assert_close(counterfactual["subgoal_features"], td["subgoal_features"])


def test_the_gym_env_has_the_scan_and_bad_values_are_config_errors():
    gym_env = HomeNavGymEnv(layout="empty_room", image_size=16, planner_iterations=300, obstacle_memory=8)
    observation, _ = gym_env.reset(seed=0)
    assert observation["obstacle_scan"].shape == (8,) and gym_env.observation_space["obstacle_scan"].contains(
        observation["obstacle_scan"]
    )
    for key, bad in (("obstacle_memory", -1), ("obstacle_memory", True), ("obstacle_memory_range", 0)):
        with pytest.raises(ConfigError, match=f"env.{key}"):
            make_env(CFG | {key: bad}, seed=0)
    with pytest.raises(ConfigError, match=r"needs a camera \(not blind\) or the map"):
        make_env(CFG | {"input": "blind"}, seed=0)
    with pytest.raises(ConfigError, match=r"env\.obstacle_memory_map: .* set obstacle_memory > 0"):
        make_env(CFG | {"obstacle_memory": 0, "obstacle_memory_map": True}, seed=0)
    with pytest.raises(ConfigError, match="env.obstacle_memory_map must be true or false"):
        make_env(CFG | {"obstacle_memory_map": "yes"}, seed=0)
