"""Unmapped clutter: placement rules, same seed same clutter, planning without it, collisions with it,
and detours that resume the sub-goal sequence."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from abn_torchrl.envs import GeodesicTeacher, HomeNavEnv, OccupancyReplanner, OracleFollower, Replanner, follow_episode
from abn_torchrl.envs.clutter import ClutterConfig, ClutterPlacer, densify
from abn_torchrl.envs.core import FORWARD
from abn_torchrl.envs.episodes import World
from abn_torchrl.envs.evaluation import rollout_episode
from abn_torchrl.envs.follower import true_map_path
from abn_torchrl.scene import load_layout
from abn_torchrl.scene.geometry import rects_overlap
from abn_torchrl.scene.layout import Furniture, items_footprints

HOMES = ["living_room", "living_dining", "bedroom_corridor"]
CLUTTER = {"min_count": 1, "max_count": 3, "blocking": 1}
SMALL = {"image_size": 16, "planner_min_iterations": 200}
SEEDS = range(8)


@pytest.fixture(scope="module")
def cluttered():
    return HomeNavEnv(HOMES, sensors=("semantic",), seed=0, clutter=CLUTTER, **SMALL)


def episodes(env, seeds=SEEDS):
    for seed in seeds:
        env.set_seed(seed)
        env.reset()
        yield seed, env.episode


def test_same_seed_same_clutter_and_the_path_ignores_it(cluttered):
    twin = HomeNavEnv(HOMES, sensors=("semantic",), seed=0, clutter=CLUTTER, **SMALL)
    bare = HomeNavEnv(HOMES, sensors=("semantic",), seed=0, **SMALL)
    runs = zip(episodes(cluttered), episodes(twin), episodes(bare), strict=True)
    for (seed, episode), (_, again), (_, mapped) in runs:
        assert episode.world.layout.clutter == again.world.layout.clutter, seed
        assert episode.world.layout.clutter and not mapped.world.layout.clutter
        assert (episode.start, episode.goal) == (mapped.start, mapped.goal), seed
        np.testing.assert_array_equal(episode.path, mapped.path)  # planned on the map without the clutter


def test_placement_rules(cluttered):
    radius = cluttered.config.robot_radius
    for seed, episode in episodes(cluttered):
        layout = episode.world.layout
        assert 1 <= len(layout.clutter) <= 3
        dense = densify(episode.path)
        blocking = [item for item in layout.clutter if (items_footprints((item,), 1.0).clearance(dense) < radius).any()]
        assert blocking, f"seed {seed}: no item on the planned path"
        ends = np.array([episode.start[:2], episode.goal])
        assert (items_footprints(layout.clutter, 1.0).clearance(ends) >= 1.0).all()
        mapped = [item.rect for item in layout.furniture] + [box.rect for box in layout.wall_boxes() if box.z0 == 0]
        for i, item in enumerate(layout.clutter):
            others = mapped + [other.rect for j, other in enumerate(layout.clutter) if j != i]
            assert not any(rects_overlap(item.rect, other) for other in others), f"seed {seed}: {item.kind} overlaps"
        assert true_map_path(episode, radius) is not None, f"seed {seed}: goal not reachable"


def test_blind_follower_collides_with_the_clutter(cluttered):
    crashes = 0
    for seed in SEEDS:
        rollout = follow_episode(cluttered, seed)
        if rollout["next", "collision"].any():
            assert cluttered.core.collided_with_clutter
            crashes += 1
    assert crashes >= 6  # at least one item stands on every path; the follower drives the path


def test_a_sub_goal_covered_by_clutter_is_reached_from_where_the_robot_fits(cluttered):
    radius, covered = cluttered.config.robot_radius, 0
    for seed, episode in episodes(cluttered, range(12)):
        fits = episode.world.clearance(episode.subgoals) >= radius
        assert (episode.subgoal_reach[fits] <= 0.04).all(), seed  # free sub-goals: no reach (up to a grid cell)
        assert (episode.subgoal_reach[~fits] > 0).all(), seed
        covered += int((~fits).sum())
        for point, reach in zip(episode.subgoals[~fits], episode.subgoal_reach[~fits], strict=True):
            angles = np.linspace(0, 2 * np.pi, 72)
            ring = point + reach * np.stack([np.cos(angles), np.sin(angles)], axis=1)
            near = point + (reach + 0.04) * (ring - point) / max(reach, 1e-9)
            assert (episode.world.clearance(ring) < radius + 0.04).all()  # nothing nearer fits
            assert (episode.world.clearance(near) >= radius - 0.04).any()  # and a point that far does
    assert covered > 0


def test_a_training_margin_moves_where_a_covered_sub_goal_is_reached_from_out_by_the_margin(cluttered):
    margin = 0.08  # preset=memory_margin's env.collision_margin: a step ending nearer than radius + margin crashes
    margined = HomeNavEnv(HOMES, sensors=("semantic",), seed=0, clutter=CLUTTER, collision_margin=margin, **SMALL)
    covered = 0
    for (seed, plain), (_, episode) in zip(episodes(cluttered, range(12)), episodes(margined, range(12)), strict=True):
        np.testing.assert_array_equal(plain.subgoals, episode.subgoals)  # the same episode: placement ignores it
        near = episode.world.clearance(episode.subgoals) < cluttered.config.robot_radius + margin - 0.04  # grid cell
        assert (episode.subgoal_reach[near] > 0).all(), seed
        was_covered = plain.subgoal_reach > 0.04
        assert (episode.subgoal_reach[was_covered] >= plain.subgoal_reach[was_covered] + margin - 0.03).all(), seed
        covered += int(was_covered.sum())
    assert covered > 0


@pytest.mark.parametrize("margin", [0.0, 0.08])
def test_a_sub_goal_in_the_middle_of_a_small_box_is_reached_from_its_sides_out_by_the_margin(margin):
    box = Furniture("carton_box", (2.5, 2.5), 0.0, (0.3, 0.3, 0.3))
    placer = ClutterPlacer(ClutterConfig(), robot_radius=0.22, robot_height=1.0, contact_margin=margin)
    (reach,) = placer.subgoal_reach(World(load_layout("empty_room"), 1.0).clearance_map, (box,), np.array([[2.5, 2.5]]))
    assert reach == pytest.approx(0.15 + 0.22 + margin, abs=0.025)  # half the box, the radius, the margin: a grid cell


def test_a_detour_round_a_blocking_item_resumes_the_sub_goals_and_earns_every_r_goal():
    tracked = HomeNavEnv(HOMES, sensors=(), seed=0, clutter=CLUTTER, subgoal_track_radius=1.0, **SMALL)
    oracle = OracleFollower(tracked, tracked.config.turn_deg / 2)  # drives round the clutter it knows
    for seed, episode in episodes(tracked, range(4)):
        recorded = RecordSubgoal(oracle, tracked)
        rollout = rollout_episode(tracked, recorded, seed)
        indices = recorded.indices
        assert not rollout["next", "collision"].any() and rollout["next", "success"][-1].item(), f"seed {seed}"
        assert tracked.core.progress.index == len(episode.subgoals) - 1
        assert indices == sorted(indices)  # the sub-goal sequence only moves on
        rewards = rollout["next", "reward"].squeeze(-1).tolist()
        goals = [round(r / 30.0) for r in rewards]  # r_goal = 30, the progress term is at most 1 per step
        assert sum(goals) == len(episode.subgoals), f"seed {seed}: {sum(goals)} r_goal for {len(episode.subgoals)}"


def test_the_oracle_plans_round_the_clutter_and_the_follower_does_not(cluttered):
    for _, episode in episodes(cluttered, range(4)):
        path = true_map_path(episode, cluttered.config.robot_radius)
        assert path is not None
        dense = densify(path)
        assert (episode.world.clearance(dense) >= cluttered.config.robot_radius).all()
        clutter = items_footprints(episode.world.layout.clutter, cluttered.config.robot_height)
        assert (clutter.clearance(densify(episode.path)) < cluttered.config.robot_radius).any()  # the map path hits it


def sighted_and_blindfolded(driver_class):
    """A wide-camera cluttered env, ``driver_class``'s driver on it, and the same driver with its views
    rendered without the clutter."""
    env = HomeNavEnv(HOMES, sensors=(), seed=0, clutter=CLUTTER, camera_fov_deg=120, **SMALL)
    driver = driver_class(env, env.config.turn_deg / 2)

    def blindfolded(tensordict):
        with env.core.renderer.clutter_hidden():
            return driver(tensordict)

    return env, driver, blindfolded


def reaches_the_goal_without_a_collision(env, policy, seed: int) -> bool:
    rollout = rollout_episode(env, policy, seed)
    return bool(rollout["next", "success"][-1].item() and not rollout["next", "collision"].any())


def test_the_replanner_drives_round_the_clutter_it_sees_and_into_the_clutter_it_cannot_see():
    env, replanner, blindfolded = sighted_and_blindfolded(Replanner)
    for seed in range(4):
        assert reaches_the_goal_without_a_collision(env, replanner, seed), f"seed {seed}"
        assert replanner.seen, f"seed {seed}: reached the goal without seeing the blocking item"
        rollout_episode(env, blindfolded, seed)
        assert not replanner.seen and env.core.collided_with_clutter, f"seed {seed}"


def test_the_occupancy_replanner_marks_only_the_clutter_drives_round_it_and_is_lost_without_its_views():
    env, replanner, blindfolded = sighted_and_blindfolded(OccupancyReplanner)
    for seed in range(4):
        assert reaches_the_goal_without_a_collision(env, replanner, seed), f"seed {seed}"
        grid = env.episode.map.clearance_map
        rows, cols = np.nonzero(replanner.occupied)
        assert len(rows), f"seed {seed}: reached the goal without marking the blocking item"
        cells = np.stack([grid.xs[cols], grid.ys[rows]], axis=1)
        clutter = items_footprints(env.episode.world.layout.clutter, env.config.robot_height)
        assert clutter.clearance(cells).max() < 0.05, f"seed {seed}: a cell away from the clutter"  # no false hits
        rollout_episode(env, blindfolded, seed)
        assert not replanner.occupied.any() and env.core.collided_with_clutter, f"seed {seed}"


def test_the_geodesic_teacher_reaches_the_goal_from_the_start_and_from_wherever_random_driving_left_it():
    env = HomeNavEnv(HOMES, sensors=(), seed=0, clutter=CLUTTER, **SMALL)
    teacher = GeodesicTeacher(env)
    for seed in range(4):
        rollout = rollout_episode(env, teacher, seed)
        assert rollout["next", "success"][-1].item() and not rollout["next", "collision"].any(), f"seed {seed}"
    rng, taken_over = np.random.default_rng(0), 0
    for seed in range(8):
        env.set_seed(seed)
        state, moved = env.reset(), 0
        for _ in range(12):  # a detour of random actions first: the teacher then starts where no path led
            state = env.step(state.set("action", torch.tensor(int(rng.integers(3)))))["next"]
            if state["done"].item():
                break
            moved += 1
        if state["done"].item():  # the random driving crashed
            continue
        taken_over += 1
        for _ in range(env.config.max_steps - moved):
            state = env.step(teacher(state))["next"]
            if state["done"].item():
                break
        assert state["success"].item() and not state["collision"].item(), f"seed {seed}: after {moved} random steps"
    assert taken_over >= 4  # 5 of the 8 random detours end without a crash


def test_a_teacher_with_a_forward_tolerance_drives_on_where_the_exact_one_re_aims_and_still_arrives():
    env = HomeNavEnv(HOMES, sensors=(), seed=0, clutter=CLUTTER, **SMALL)
    exact, tolerant = GeodesicTeacher(env), GeodesicTeacher(env, forward_tolerance_m=0.05)
    forward = exact_forward = 0
    for seed in range(4):
        env.set_seed(seed)
        state = env.reset()
        while not state["done"].item():
            action, exact_action = tolerant.act(), exact.act()
            assert exact_action != FORWARD or action == FORWARD  # it drives wherever the exact teacher does
            forward, exact_forward = forward + (action == FORWARD), exact_forward + (exact_action == FORWARD)
            state = env.step(state.set("action", torch.tensor(action)))["next"]
        assert state["success"].item() and not state["collision"].item(), f"seed {seed}"
    assert forward > exact_forward  # and on some states where the exact one turns
    with pytest.raises(ValueError, match="forward_tolerance_m must be >= 0"):
        GeodesicTeacher(env, forward_tolerance_m=-0.1)


def test_a_view_is_rendered_once_per_pose_and_scene_and_again_when_the_clutter_is_hidden(cluttered, monkeypatch):
    renderer = cluttered.core.renderer
    pictures = []
    take_picture = renderer._take_picture
    monkeypatch.setattr(renderer, "_take_picture", lambda pose: pictures.append(pose) or take_picture(pose))
    for _, episode in episodes(cluttered):  # from the start, facing the first item
        (x, y, _), (cx, cy) = episode.start, episode.world.layout.clutter[0].position
        facing = (x, y, math.atan2(cy - y, cx - x))
        cluttered.core.renderer.render(facing, ("semantic",))
        if np.isin(renderer.entity_view(facing)[0], renderer.clutter_entity_ids).any():
            break
    else:
        pytest.fail("no start sees its first clutter item")
    before = len(pictures)
    ids, depth = renderer.entity_view(facing)
    points = renderer.world_points()
    assert len(pictures) == before  # the render's picture, not a new one
    renderer.entity_view((x, y, facing[2] + math.pi))
    again, again_depth = renderer.entity_view(facing)
    assert len(pictures) == before + 2
    np.testing.assert_array_equal(again, ids)
    np.testing.assert_array_equal(again_depth, depth)
    np.testing.assert_array_equal(renderer.world_points(), points)
    with renderer.clutter_hidden():
        hidden = renderer.entity_view(facing)[0]
    assert len(pictures) == before + 3 and not np.isin(hidden, renderer.clutter_entity_ids).any()
    np.testing.assert_array_equal(renderer.entity_view(facing)[0], ids)  # the items back, and a new picture
    assert len(pictures) == before + 4


def test_bad_clutter_options_name_the_key():
    with pytest.raises(ValueError, match="clutter.min_count"):
        ClutterConfig(min_count=4, max_count=2)
    with pytest.raises(ValueError, match="clutter.kinds"):
        ClutterConfig(kinds=("piano",))
    with pytest.raises(ValueError, match="clutter: unknown keys"):
        HomeNavEnv("living_room", clutter={"count": 3}, **SMALL)


class RecordSubgoal:
    """Wraps a policy; records the env's current sub-goal index at every step."""

    def __init__(self, policy, env) -> None:
        self.policy, self.env, self.indices = policy, env, []

    def __call__(self, tensordict):
        self.indices.append(self.env.core.progress.index)
        return self.policy(tensordict)
