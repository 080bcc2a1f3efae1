"""PathProgress: sub-goals passed by progress along the path, never by leaving it or going back."""

from __future__ import annotations

import numpy as np
import pytest

from abn_torchrl.envs.progress import PathProgress
from abn_torchrl.planning import split_path

STRAIGHT = np.array([[0.0, 0.0], [4.0, 0.0]])


def tracker(path, **kwargs) -> PathProgress:
    options = {"subgoal_radius_m": 0.2, "track_radius_m": 1.0, "window_m": 2.0, **kwargs}
    reach = options.pop("reach", None)
    return PathProgress(path, split_path(path, 1.0), reach=reach, **options)


def test_sub_goal_arcs_lie_along_the_path():
    progress = tracker(STRAIGHT)
    np.testing.assert_allclose(progress.subgoal_arcs, [1.0, 2.0, 3.0, 4.0])


def test_passing_a_sub_goal_beside_it_advances_once():
    progress = tracker(STRAIGHT)
    assert progress.update(np.array([0.6, 0.7])) == 0  # beside the path, short of sub-goal 0
    assert progress.update(np.array([1.1, 0.7])) == 1  # past it, 0.7 m to the side: passed
    assert progress.index == 1 and progress.subgoal.tolist() == [2.0, 0.0]
    assert progress.update(np.array([1.2, 0.6])) == 0  # no second reward for the same sub-goal


def test_progress_does_not_count_far_from_the_path_nor_go_back():
    progress = tracker(STRAIGHT)
    assert progress.update(np.array([2.5, 1.5])) == 0  # 1.5 m off the path: beyond track_radius_m
    assert progress.progress == 0.0
    progress.update(np.array([1.5, 0.0]))
    progress.update(np.array([0.2, 0.0]))  # driving back keeps the progress made
    assert progress.progress == pytest.approx(1.5) and progress.index == 1


def test_without_tracking_only_the_radius_and_the_reach_pass_a_sub_goal():
    progress = tracker(STRAIGHT, track_radius_m=0.0, reach=np.array([0.0, 0.3, 0.0, 0.0]))
    assert progress.update(np.array([1.3, 0.5])) == 0  # past sub-goal 0, but 0.58 m from it
    assert progress.update(np.array([1.1, 0.1])) == 1
    assert progress.update(np.array([2.0, 0.45])) == 1  # sub-goal 1 is covered: reached from 0.2 + 0.3 m


def test_the_radius_rule_still_passes_a_sub_goal_at_a_corner():
    corner = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]])
    progress = tracker(corner)
    assert progress.update(np.array([0.85, 0.1])) == 1  # 0.18 m from the corner sub-goal
    assert progress.subgoal.tolist() == [1.0, 1.0]


def test_a_path_folding_back_does_not_jump_to_its_later_leg():
    u_turn = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 0.6], [0.0, 0.6]])  # the return leg runs 0.6 m away
    progress = tracker(u_turn, window_m=2.0)
    progress.update(np.array([0.5, 0.45]))  # nearer the return leg than the first one
    assert progress.progress == pytest.approx(0.5) and progress.index == 0


def test_the_goal_is_never_passed_by_progress():
    progress = tracker(STRAIGHT)
    for x in np.arange(0.25, 4.6, 0.25):
        progress.update(np.array([x, 0.5]))
    assert progress.index == len(progress.subgoals) - 1  # current sub-goal: the goal, reached only by goal_radius
