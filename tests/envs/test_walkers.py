"""Walking persons (``clutter.walkers``): where they walk, that they move and are seen moving, that driving into
one is a clutter collision, and that they wait for the robot instead of walking into it."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from abn_torchrl.envs import baseline_policy, make_env
from abn_torchrl.envs.clutter import ClutterConfig, Walker, densify
from abn_torchrl.envs.core import FORWARD, TURN_LEFT, TURN_RIGHT, HomeNavConfig, HomeNavCore
from abn_torchrl.envs.evaluation import run_trial
from abn_torchrl.envs.follower import true_map_path
from abn_torchrl.evaluate import column_env, evaluation_config
from abn_torchrl.scene.geometry import rects_overlap
from abn_torchrl.scene.layout import Furniture, items_footprints

ROOT = Path(__file__).resolve().parents[2]
HOMES = ("living_room", "living_dining", "bedroom_corridor")
SMALL = {"image_size": 16, "planner_min_iterations": 200}
SEEDS = range(6)


def core(collision_margin: float = 0.0, **clutter) -> HomeNavCore:
    config = HomeNavConfig(layout=HOMES, sensors=("semantic",), clutter=clutter, collision_margin=collision_margin,
                           **SMALL)  # fmt: skip
    return HomeNavCore(config, seed=0)


@pytest.fixture(scope="module")
def walking():
    return core(min_count=1, max_count=2, walkers=1)


def episodes(nav: HomeNavCore, seeds=SEEDS):
    for seed in seeds:
        nav.seed(seed)
        nav.reset()
        yield seed, nav.episode


def test_a_walker_crosses_the_planned_path_clear_of_what_stands_and_of_start_and_goal(walking):
    twin = core(min_count=1, max_count=2, walkers=1)
    for (seed, episode), (_, again) in zip(episodes(walking), episodes(twin), strict=True):
        (walker,) = episode.walkers
        assert walker == again.walkers[0], seed  # the same seed, the same walker
        middle = np.add(walker.a, walker.b) / 2
        assert np.linalg.norm(densify(episode.path) - middle, axis=1).min() < 0.02, seed  # its way centres on the path
        assert 0.8 - 1e-9 <= math.dist(walker.a, walker.b) <= 1.6 + 1e-9
        layout = episode.world.layout
        assert layout.clutter[-1] == walker.at(0.0) and episode.fixed_world.layout.clutter == layout.clutter[:-1]
        standing = [item.rect for item in layout.furniture + episode.fixed_world.layout.clutter]
        standing += [box.rect for box in layout.wall_boxes() if box.z0 == 0]
        ends = np.array([episode.start[:2], episode.goal])
        for pose in walker.route():
            assert not any(rects_overlap(pose.rect, other) for other in standing), seed
            assert (items_footprints((pose,), 1.0).clearance(ends) >= 1.0).all(), seed


@pytest.mark.parametrize("phase_m", [0.0, 0.37, 1.95])
def test_a_walkers_route_holds_both_ends_and_every_place_it_walks_through(phase_m):
    person = Furniture("person", (0.0, 0.0), 0.0, (0.5, 0.3, 1.7))
    walker = Walker(person, (1.0, 1.0), (1.73, 1.0), phase_m, 0.1)  # a span that is no multiple of the step
    route = walker.route(step_m=0.1)
    places = np.array([pose.position for pose in route])
    assert np.allclose(places[0], walker.a) and np.allclose(places[-1], walker.b)
    assert np.linalg.norm(np.diff(places[::2], axis=0), axis=1).max() <= 0.1 + 1e-9
    for walked in np.linspace(0.0, 2 * 0.73, 41):  # there and back: each pose lies between two route poses
        pose = walker.at(float(walked))
        facing = [p for p in route if math.isclose(math.cos(p.yaw - pose.yaw), 1.0, abs_tol=1e-9)]
        assert min(math.dist(p.position, pose.position) for p in facing) <= 0.05 + 1e-9


def test_without_walkers_the_held_out_episodes_are_those_of_the_reference_table():
    """The blind follower's trials in Table I (``outputs/reference/navigation_clutter/``) are those from before walkers
    existed (its 150 trials there equal the 2026-12-17 table's in every field): its first seen trials repeat step for
    step (its collisions depend on where the clutter stands)."""
    cfg = evaluation_config()
    env = make_env(OmegaConf.to_container(column_env(cfg.env, "seen", cfg.homes, None), resolve=True))
    rows = json.loads((ROOT / "outputs/reference/navigation_clutter/navigation.json").read_text())
    (follower,) = [row for row in rows if row["agent"] == "follower" and row["column"] == "seen"]
    for before in follower["trials_detail"][:4]:
        again = run_trial(env, baseline_policy("follower", env), before["seed"])
        assert (again["steps"], again["collision"]) == (before["steps"], before["collision"]), before["seed"]
        assert again["travelled_m"] == pytest.approx(before["travelled_m"], abs=1e-5)


def test_a_walker_walks_there_and_back_and_the_camera_sees_it_where_it_is(walking):
    walking.seed(1)
    walking.reset()
    (walker,) = walking.episode.walkers
    span, speed = math.dist(walker.a, walker.b), walker.speed_m
    start, middle = walking.episode.start, np.add(walker.a, walker.b) / 2
    looking = (start[0], start[1], math.atan2(middle[1] - start[1], middle[0] - start[0]))  # from the start, at it
    entity = walking.renderer.clutter_entity_ids[-1]
    positions, views = [], []
    for _ in range(round(2 * span / speed)):  # one way there and back, turning in place at the start
        walking.step(TURN_LEFT)
        positions.append(np.array(walking.walkers[0].position))
        views.append(walking.renderer.entity_view(looking)[0] == entity)
    walked = [walker.at(speed * (k + 1)).position for k in range(len(positions))]
    np.testing.assert_allclose(positions, walked)  # a step each env step: it never waited, the robot is 1 m away
    along = [np.dot(p - walker.a, np.subtract(walker.b, walker.a)) / span**2 for p in positions]
    assert min(along) >= -1e-9 and max(along) <= 1 + 1e-9  # it stays on its way
    assert np.sign(np.diff(along)).tolist().count(-1) and np.sign(np.diff(along)).tolist().count(1)  # and turns back
    with pytest.raises(ValueError, match="move_clutter moves clutter item"):
        walking.renderer.move_clutter(
            len(walking.renderer.clutter_entity_ids) - 1, walking.episode.world.layout.furniture[0]
        )
    assert min(view.sum() for view in views) > 0  # in view all the way
    assert all(not np.array_equal(a, b) for a, b in zip(views, views[1:], strict=False))  # and seen moving


def test_the_homes_so_far_hold_the_walker_where_each_step_found_it(walking):
    walking.seed(1)
    walking.reset()
    trail = []
    for _ in range(6):
        trail.append(walking.walkers[0])
        walking.step(TURN_LEFT)
    trail.append(walking.walkers[0])
    homes = walking.layouts_so_far()
    assert len(homes) == 7 and homes[-1] == walking.layout_now
    assert [home.clutter[-1] for home in homes] == trail and len({item.position for item in trail}) == 7
    assert all(home.clutter[:-1] == walking.episode.fixed_world.layout.clutter for home in homes)


def test_the_same_episode_again_draws_its_walker_where_it_starts(walking):
    """A replayed episode (``env.replay_failed``, a gym reset to the same seed) loads the layout it loaded before: the
    camera must show the walker back at its start, where the collision checks put it, not where it stopped."""
    walking.seed(1)
    walking.reset()
    start = walking.episode.start
    (walker,) = walking.episode.walkers
    middle = np.add(walker.a, walker.b) / 2
    looking = (start[0], start[1], math.atan2(middle[1] - start[1], middle[0] - start[0]))

    def walker_pixels():
        return walking.renderer.entity_view(looking)[0] == walking.renderer.clutter_entity_ids[-1]

    fresh = walker_pixels()
    for _ in range(6):
        walking.step(TURN_LEFT)
    assert not np.array_equal(walker_pixels(), fresh)  # it walked
    walking.seed(1)
    walking.reset()
    np.testing.assert_allclose(walking.walkers[0].position, walker.at(0.0).position)
    np.testing.assert_array_equal(walker_pixels(), fresh)


def test_the_oracle_plans_through_where_a_walker_starts(walking):
    """A walker has no fixed place: the oracle plans on what stands (``episode.fixed_world``), so its path may cross a
    walker's start pose, which planning on ``episode.world`` would keep the robot's radius away from."""
    radius, height = walking.config.robot_radius, walking.config.robot_height
    gaps = [items_footprints((episode.walkers[0].at(0.0),), height).clearance(densify(true_map_path(episode, radius)))
            for _, episode in episodes(walking, range(3))]  # fmt: skip
    assert min(float(gap.min()) for gap in gaps) < radius


def drive_the_path_blind(nav: HomeNavCore, seed: int) -> tuple[bool, bool, float]:
    """The sub-goal follower on ``nav``: (success, clutter collision, the least gap between the robot's disc and
    any obstacle over the episode)."""
    nav.seed(seed)
    out, gap = nav.reset(), math.inf
    for _ in range(400):
        angle, _ = nav.subgoal()
        action = FORWARD if abs(angle) < math.radians(12) else TURN_LEFT if angle > 0 else TURN_RIGHT
        out = nav.step(action)
        gap = min(gap, float(nav.clearance(np.array(nav.pose[:2]))[0]) - nav.config.robot_radius)
        if out["done"][0]:
            break
    return bool(out["success"][0]), nav.collided_with_clutter, gap


@pytest.mark.parametrize("margin", [0.0, 0.08])
def test_a_blind_driver_runs_into_walkers_that_wait_for_it_instead_of_walking_into_it(margin):
    walkers = core(margin, min_count=1, max_count=0, walkers=1)  # conf's min_count: the walkers alone
    empty = core(margin, min_count=1, max_count=0)
    runs = [(drive_the_path_blind(walkers, seed), drive_the_path_blind(empty, seed)) for seed in range(8)]
    assert all(bare[0] for _, bare in runs)  # the planned path is free without them
    assert sum(walked[1] for walked, _ in runs) >= 4  # a walker is a clutter collision for a driver without eyes
    assert all(walked[2] >= margin for walked, _ in runs)  # nobody walked into the robot, nor into its margin


def test_bad_walker_options_name_the_key():
    with pytest.raises(ValueError, match="clutter.walkers"):
        ClutterConfig(walkers=-1)
    with pytest.raises(ValueError, match="clutter.walker_speed_m"):
        ClutterConfig(walkers=1, walker_speed_m=0)
    with pytest.raises(ValueError, match=r"clutter.walker_speed_m must be at most 0.22"):
        ClutterConfig(walkers=1, walker_speed_m=0.5)  # it could pass the robot between two checks
    assert ClutterConfig(max_count=0, walkers=1).enabled and not ClutterConfig(max_count=0).enabled
