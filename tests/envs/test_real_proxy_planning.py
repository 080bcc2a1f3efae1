"""plan_on_nominal_layout: start, goal and RRT* path from the nominal map, the episode in the shifted layout."""

from __future__ import annotations

import copy
import math

import gymnasium as gym
import numpy as np
import pytest
import yaml

import abn_torchrl  # noqa: F401  registers abn_torchrl/HomeNav-v0
from abn_torchrl.envs import HomeNavEnv
from abn_torchrl.envs.core import HomeNavConfig, HomeNavCore
from abn_torchrl.envs.episodes import World
from abn_torchrl.scene import load_layout

HOMES = ("living_room", "living_dining", "bedroom_corridor")
SHIFTED = {"layout": HOMES, "image_size": 16, "planner_min_iterations": 200, "jitter_m": 0.1, "jitter_deg": 5.0}


@pytest.mark.parametrize("on_nominal", [True, False])
def test_path_is_planned_on_the_nominal_layout_only_with_the_option(on_nominal):
    core = HomeNavCore(HomeNavConfig(plan_on_nominal_layout=on_nominal, **SHIFTED), seed=0)
    cfg = core.config
    for _ in range(2):
        rng = copy.deepcopy(core._rng)  # replay this reset's draws by hand: layout, shift, then the episode
        layout = core.layouts[int(rng.integers(len(core.layouts)))]
        shifted = layout.randomized(rng, cfg.jitter_m, math.radians(cfg.jitter_deg), cfg.swap_prob)
        nominal = World(layout, cfg.robot_height)
        expected = core.sampler.sample(nominal if on_nominal else World(shifted, cfg.robot_height), rng)
        core.reset()
        episode = core.episode
        assert episode.world.layout == shifted != layout
        assert core.renderer.layout == shifted
        assert (episode.start, episode.goal) == (expected.start, expected.goal)
        np.testing.assert_array_equal(episode.path, expected.path)
        np.testing.assert_array_equal(episode.subgoals, expected.subgoals)
        assert core.is_free(*episode.start[:2])  # in the shifted world, where collisions are checked
        if on_nominal:
            steps = [np.linspace(a, b, 20) for a, b in zip(episode.path[:-1], episode.path[1:], strict=True)]
            assert nominal.clearance(np.concatenate(steps)).min() >= cfg.robot_radius + 0.9 * cfg.planning_margin


def test_a_start_inside_the_shifted_furniture_is_redrawn(tmp_path):
    """Nominal map: the empty room; episode world: the same room with a 3 m x 3 m table in the middle."""
    path = tmp_path / "table_room.yaml"
    table = {"kind": "table", "position": [2.5, 2.5], "size": [3.0, 3.0, 0.7]}
    path.write_text(yaml.safe_dump({"name": "table_room", "size": [5.0, 5.0], "furniture": [table]}))
    core = HomeNavCore(HomeNavConfig(layout="empty_room", image_size=16, planner_min_iterations=200))
    nominal, world = (World(load_layout(name), 1.0) for name in ("empty_room", str(path)))
    redrawn = 0
    for seed in range(6):
        plain = core.sampler.sample(nominal, np.random.default_rng(seed))
        episode = core.sampler.sample(world, np.random.default_rng(seed), plan_world=nominal)
        assert episode.world is world
        assert world.clearance(np.array(episode.start[:2]))[0] >= core.config.robot_radius
        redrawn += episode.start != plain.start
    assert redrawn > 0


def test_same_seed_same_episodes_in_torchrl_and_gymnasium():
    options = {"plan_on_nominal_layout": True, **SHIFTED}
    episodes = []
    for _ in range(2):
        env = HomeNavEnv(seed=3, **options)
        env.reset()
        episodes.append(env.episode)
    gym_env = gym.make("abn_torchrl/HomeNav-v0", **options)
    gym_env.reset(seed=3)
    episodes.append(gym_env.unwrapped.core.episode)
    for episode in episodes[1:]:
        assert (episode.start, episode.goal) == (episodes[0].start, episodes[0].goal)
        assert episode.path.tobytes() == episodes[0].path.tobytes()
        assert episode.world.layout == episodes[0].world.layout


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_bad_value_is_a_clear_error(value):
    with pytest.raises(ValueError, match="plan_on_nominal_layout must be true or false"):
        HomeNavConfig(plan_on_nominal_layout=value)
