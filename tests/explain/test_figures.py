"""input_to_rgb: the network image as a picture, of a frame stack its newest frame."""

from __future__ import annotations

import numpy as np

from abn_torchrl.explain import input_to_rgb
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
