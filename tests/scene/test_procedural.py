"""Procedural homes: seeded, valid, connected and plannable; bad generator files name the key."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from scipy import ndimage

from abn_torchrl.envs import EpisodeSampler, HomeNavEnv, World
from abn_torchrl.planning import PlannerConfig
from abn_torchrl.scene import LayoutError
from abn_torchrl.scene.geometry import ClearanceMap
from abn_torchrl.scene.homes import load_homes
from abn_torchrl.scene.layout import available_layouts, available_scenes, items_footprints
from abn_torchrl.scene.procedural import AGAINST_WALL


def generator_file(tmp_path, **options) -> str:
    data = {"generator": "procedural", "name": "gen", "seed": 3, "pool_size": 6, **options}
    path = tmp_path / "gen.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.fixture(scope="module")
def pool(tmp_path_factory):
    return load_homes(generator_file(tmp_path_factory.mktemp("procedural")))


def test_the_shipped_generator_is_a_scene_but_not_a_layout():
    assert "procedural" in available_scenes() and "procedural" not in available_layouts()
    homes = load_homes("procedural")
    assert len(homes) == 32 and len({home.name for home in homes}) == 32
    assert {len(home.walls) for home in homes} == {0, 1, 2}


def test_same_seed_same_homes_and_another_seed_other_homes(tmp_path, pool):
    assert load_homes(generator_file(tmp_path)) == pool
    other = load_homes(generator_file(tmp_path, seed=4))
    assert [home.furniture for home in other] != [home.furniture for home in pool]


def test_every_home_has_one_connected_free_floor_and_is_plannable(pool):
    sampler = EpisodeSampler(0.22, 0.18, 2.5, PlannerConfig(iterations=5000, min_iterations=200))
    for home in pool:
        world = World(home, robot_height=1.0)
        free = ClearanceMap(world.footprints, home.bounds).values >= 0.4
        assert ndimage.label(free)[1] == 1, home.name
        for seed in range(3):
            episode = sampler.sample(world, np.random.default_rng(seed))
            assert np.linalg.norm(np.subtract(episode.goal, episode.start[:2])) >= 2.5
        kinds = {item.kind for item in home.furniture}
        assert kinds, f"{home.name} has no furniture"


def test_tables_have_their_chairs_and_storage_stands_at_a_wall(pool):
    for home in pool:
        walls = items_footprints((), 1.0, [box.rect for box in home.wall_boxes() if box.z0 == 0.0])
        for item in home.furniture:
            if item.kind in AGAINST_WALL:  # its centre is half its depth (plus 2 cm) in front of a wall face
                gap = walls.clearance(np.array(item.position))[0]
                assert gap <= item.size[1] / 2 + 0.03, f"{home.name}: {item.kind} stands {gap:.2f} m from any wall"
    chairs = [sum(item.kind == "chair" for item in home.furniture) for home in pool]
    tables = [sum(item.kind == "table" for item in home.furniture) for home in pool]
    assert all(t <= 1 for t in tables) and any(c >= 2 for c in chairs)


def test_the_env_trains_on_a_pool_and_keeps_the_scene_alive(pool, tmp_path):
    env = HomeNavEnv(generator_file(tmp_path), sensors=("semantic",), image_size=16, seed=0, planner_min_iterations=200)
    assert len(env.layouts) == 6
    scene = env.renderer.scene
    names = set()
    for seed in range(6):
        env.set_seed(seed)
        env.reset()
        names.add(env.episode.world.layout.name)
    assert len(names) >= 3 and env.renderer.scene is scene  # rebuilt in place, never a new scene


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"pool_size": 0}, "pool_size must be at least 1"),
        ({"size_x": [2.0, 4.0]}, "rooms need at least 3 m a side"),
        ({"partitions": [0, 3]}, "partitions: at most 2"),
        ({"furniture": [8, 2]}, "furniture must be a range"),
        ({"colour": "red"}, "unknown keys ['colour']"),
        ({"generator": "fractal"}, "unknown generator 'fractal'"),
    ],
)
def test_bad_generator_files_name_the_key(tmp_path, options, message):
    with pytest.raises(LayoutError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_homes(generator_file(tmp_path, **options))
