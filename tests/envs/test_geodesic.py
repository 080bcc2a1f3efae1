"""Geodesic distances on the true map and the progress reward built on them."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from abn_torchrl.envs import HomeNavEnv
from abn_torchrl.envs.core import FORWARD, Rewards
from abn_torchrl.envs.geodesic import GeodesicDistance
from abn_torchrl.scene.geometry import ClearanceMap, Footprints

RADIUS = 0.2
# a wall at x = 2.5 from y = 0.5 to 3.5 in a 5 x 5 m square: the way from (1, 2) to (4, 2) goes round its end
WALL = Footprints(rects=np.array([[2.5, 2.0, 0.1, 1.5, 0.0]]), circles=np.zeros((0, 3)))


def test_open_floor_distance_is_euclidean_within_the_grid_error():
    geodesic = geodesic_in(Footprints(np.zeros((0, 5)), np.zeros((0, 3))))
    field = geodesic.field((4.0, 2.0), 0.2)
    for point in [(1.0, 2.0), (1.0, 4.0), (3.0, 3.0)]:
        euclidean = math.dist(point, (4.0, 2.0)) - 0.2
        assert euclidean <= geodesic.at(field, point) <= 1.09 * euclidean + 0.08  # 8-neighbour steps
    assert geodesic.at(field, (4.05, 2.0)) < 0.05


def test_at_points_is_at_of_each_point_and_inf_in_the_wall_and_off_the_grid():
    geodesic = geodesic_in(WALL)
    field = geodesic.field((4.0, 2.0), 0.2)
    points = np.random.default_rng(0).uniform(0.0, 5.0, size=(300, 2))  # on the floor, beside the wall, in it
    distances = geodesic.at_points(field, points)
    np.testing.assert_array_equal(distances, [geodesic.at(field, point) for point in points])
    in_wall = (np.abs(points[:, 0] - 2.5) < 0.1 + RADIUS - 0.1) & (np.abs(points[:, 1] - 2.0) < 1.5)
    assert in_wall.any() and np.isinf(distances[in_wall]).all() and np.isfinite(distances[~in_wall]).any()
    assert np.isinf(geodesic.at_points(field, [(-1.0, 2.0), (2.0, 7.0)])).all()


def test_the_way_round_a_wall_is_longer_than_the_straight_line():
    geodesic = geodesic_in(WALL)
    field = geodesic.field((4.0, 2.0), 0.2)
    # round the wall's end at (2.5, 3.5 + 0.1 + robot radius): two straight legs at least
    corner = (2.5, 3.5 + RADIUS)
    shortest = math.dist((1.0, 2.0), corner) + math.dist(corner, (4.0, 2.0)) - 0.2
    assert shortest <= geodesic.at(field, (1.0, 2.0)) <= 1.1 * shortest


def test_a_closed_off_target_is_unreachable_and_a_target_inside_an_obstacle_is_entered_at_its_edge():
    box = Footprints(rects=np.array([[4.0, 2.0, 0.3, 0.3, 0.0]]), circles=np.zeros((0, 3)))
    geodesic = geodesic_in(box)
    field = geodesic.field((4.0, 2.0), 0.1)  # the disc lies inside the box
    assert math.isfinite(geodesic.at(field, (1.0, 2.0)))
    walled = Footprints(rects=np.array([[2.5, 2.5, 0.1, 2.5, 0.0]]), circles=np.zeros((0, 3)))  # splits the room
    assert geodesic_at(walled, (4.0, 2.0), (1.0, 2.0)) == math.inf


def geodesic_in(footprints) -> GeodesicDistance:
    """The 5 cm geodesic grid of a 5 x 5 m square, from its 2.5 cm clearance grid."""
    cmap = ClearanceMap(footprints, (0, 5, 0, 5))
    return GeodesicDistance.from_clearance(cmap.values, cmap.xs, cmap.ys, RADIUS)


def geodesic_at(footprints, target, point) -> float:
    geodesic = geodesic_in(footprints)
    return geodesic.at(geodesic.field(target, 0.2), point)


def test_geodesic_progress_matches_euclidean_progress_on_open_floor():
    """In an empty room the two measures pay nearly the same for each forward step."""
    rewards = {}
    for progress in ("euclidean", "geodesic"):
        env = HomeNavEnv("empty_room", sensors=(), seed=3, rewards={"progress": progress}, image_size=16)
        env.set_seed(3)
        td = env.reset()
        steps = []
        for _ in range(6):
            td["action"] = torch.tensor(FORWARD)
            td = env.step(td)["next"]
            if td["done"].item():
                break
            steps.append(td["reward"].item())
        rewards[progress] = steps
    assert len(rewards["euclidean"]) == len(rewards["geodesic"]) > 0
    assert rewards["geodesic"] == pytest.approx(rewards["euclidean"], abs=0.4)  # 4 x (0.08 x 0.25 m + cell)


def test_the_env_grid_is_the_true_map_with_the_clutter():
    """Built from the home's cached grid plus the clutter, it equals the grid of the whole true map."""
    env = HomeNavEnv(["living_room", "living_dining"], sensors=(), seed=0, image_size=16,
                     clutter={"min_count": 2, "max_count": 3}, rewards={"progress": "geodesic"})  # fmt: skip
    for seed in range(3):
        env.set_seed(seed)
        env.reset()
        true_map = env.episode.world.clearance_map  # computed from scratch, clutter included
        expected = GeodesicDistance.from_clearance(true_map.values, true_map.xs, true_map.ys, env.config.robot_radius)
        assert np.array_equal(env.core.geodesic.free, expected.free)
        for item in env.episode.world.layout.clutter:  # an item's centre is no free cell
            col, row = ((np.array(item.position) - expected.origin) / expected.resolution).astype(int)
            assert not expected.free[row, col]


def test_an_unknown_progress_measure_names_the_key():
    with pytest.raises(ValueError, match="rewards.progress"):
        Rewards(progress="manhattan")
