"""input_to_rgb: the network image as a picture, of a frame stack its newest frame; the rollout GIF's map per step."""

from __future__ import annotations

from dataclasses import replace

import imageio.v2 as imageio
import numpy as np

from abn_torchrl.explain import input_to_rgb, save_rollout_gif
from abn_torchrl.scene import load_layout
from abn_torchrl.scene.layout import Furniture
from abn_torchrl.scene.renderer import SEMANTIC_PALETTE


def test_semantic_one_hot_takes_the_class_colours():
    image = np.zeros((3, 2, 2))
    image[1] = 1.0  # every pixel class 1
    np.testing.assert_allclose(input_to_rgb(image, "semantic"), np.broadcast_to(SEMANTIC_PALETTE[1] / 255.0, (2, 2, 3)))


def test_a_frame_stack_shows_its_newest_frame():
    older, newest = np.zeros((3, 2, 2)), np.random.default_rng(0).random((3, 2, 2))
    np.testing.assert_allclose(input_to_rgb(np.concatenate([older, older, newest]), "rgb"), np.moveaxis(newest, 0, -1))
    depth = np.stack([np.zeros((2, 2)), np.full((2, 2), 0.25)])
    np.testing.assert_allclose(input_to_rgb(depth, "depth"), np.full((2, 2, 3), 0.25))


def test_each_frame_draws_the_home_as_its_step_found_it(tmp_path):
    """A walker drawn where it was at each step: the map panels differ exactly where the homes do."""
    steps, size = 2, 16
    poses = np.array([[1.0, 1.0, 0.0]] * (steps + 1))
    episode = {"start": (1.0, 1.0, 0.0), "goal": (3.0, 1.0), "path": poses[:, :2], "subgoals": poses[1:, :2]}
    home = load_layout("empty_room")
    person = Furniture("person", (2.0, 2.0), 0.0, (0.5, 0.3, 1.7))
    walked = replace(home, clutter=(replace(person, position=(2.0, 3.0)),))
    images, maps, actions = np.zeros((steps, 3, size, size)), np.zeros((steps, size, size)), np.zeros(steps, int)
    still = imageio.mimread(save_rollout_gif(tmp_path / "still.gif", [replace(home, clutter=(person,))] * 3, poses,
                                             images, maps, actions, "semantic", episode))  # fmt: skip
    moving = imageio.mimread(save_rollout_gif(tmp_path / "moving.gif", [replace(home, clutter=(person,)), walked,
                                              walked], poses, images, maps, actions, "semantic", episode))  # fmt: skip
    assert np.array_equal(still[0], moving[0]) and not np.array_equal(still[1], moving[1])
