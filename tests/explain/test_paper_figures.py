"""Fig. 4 and Fig. 5 as numbers: image thirds, the nearest obstacle's side, and the sub-goal sweep."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from abn_torchrl.explain.paper_figures import nearest_obstacle_masks, side_of, subgoal_sweep, thirds_by_action
from abn_torchrl.modules import AttentionBranch, ExplainedQNetwork, NavQNetwork
from abn_torchrl.transforms.segmentation import class_image


def test_the_side_is_the_third_of_the_mask_centroid():
    masks = np.zeros((4, 6, 9), bool)
    masks[0, :, 0:2] = True
    masks[1, 2, 4] = True
    masks[2, :, 7:] = True
    assert side_of(masks).tolist() == [0, 1, 2, -1]


@pytest.mark.parametrize("encoding", ["onehot", "color"])
def test_the_nearest_semantic_obstacle_is_its_lowest_row(encoding):
    image = class_image("floor", (1, 8, 9), encoding).numpy()
    wall, furniture = (class_image(c, (1, 1), encoding).numpy()[0] for c in ("wall", "furniture"))
    image[0, :, 0:3, :] = wall  # far: the top rows
    image[0, :, 5, 6:9] = furniture  # nearer, on the right
    masks = nearest_obstacle_masks(image, {"input": "semantic", "semantic_encoding": encoding})
    assert masks[0].sum() == 3 and masks[0, 5, 6:].all() and side_of(masks).tolist() == [2]


def test_of_a_frame_stack_the_newest_frame_holds_the_nearest_obstacle():
    older = class_image("wall", (1, 8, 9), "onehot").numpy()  # all wall: its lowest row would be row 7
    newest = class_image("floor", (1, 8, 9), "onehot").numpy()
    newest[0, :, 5, 6:9] = class_image("furniture", (1, 1), "onehot").numpy()[0]
    masks = nearest_obstacle_masks(np.concatenate([older, older, newest], 1), {"input": "semantic"})
    assert masks[0].sum() == 3 and masks[0, 5, 6:].all()


def test_the_nearest_depth_pixels_and_no_answer_for_rgb():
    depth = np.full((1, 1, 4, 6), 0.8, np.float32)
    depth[0, 0, 2, 0] = 0.1  # 0.5 m at 5 m max depth, on the left
    masks = nearest_obstacle_masks(depth, {"input": "depth", "max_depth": 5.0})
    assert masks.sum() == 1 and side_of(masks).tolist() == [0]
    assert nearest_obstacle_masks(depth, {"input": "rgb"}) is None


def test_thirds_per_action_and_per_side():
    maps = np.zeros((3, 2, 6))
    maps[0, :, :2] = 1.0  # all mass left
    maps[1, :, 4:] = 1.0  # all mass right
    maps[2] = 1.0
    table = thirds_by_action(maps, np.array([1, 2, 1]), sides=np.array([0, 2, 1]))
    assert table["turn_left"]["count"] == 2 and table["turn_left"]["left"] == pytest.approx(2 / 3)
    assert table["turn_right"]["right"] == 1.0 and table["forward"]["count"] == 0 and "left" not in table["forward"]
    assert table["turn_left"]["by_obstacle_side"]["left"]["left"] == 1.0
    assert table["turn_left"]["by_obstacle_side"]["right"] == {"count": 0}


def test_the_sweep_reports_a_change_per_angle():
    torch.manual_seed(0)
    dqn = NavQNetwork(3, channels=(4, 8, 8), hidden=16, image_size=16, subgoal_scalars=5).eval()
    model = ExplainedQNetwork(dqn, AttentionBranch(dqn.feature_channels).eval())
    images, subgoals = torch.rand(6, 3, 16, 16), torch.rand(6, 5)
    sweep = subgoal_sweep(model, images, subgoals, distance_m=1.0)
    assert set(sweep) == {"+pi/4", "-pi/4"}
    for x in sweep.values():
        assert x["relative_mean_abs_difference"] > 0 and 0 <= x["action_changed"] <= 1
