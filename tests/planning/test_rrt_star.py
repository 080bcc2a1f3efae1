"""Tests of abn_torchrl.planning.rrt_star against the real OMPL."""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import ompl.util as ou
import pytest

from abn_torchrl.planning import PathNotFound, PlannerConfig, plan_path, split_path

ROOM = (0.0, 8.0, 0.0, 8.0)
DOOR = (3.5, 4.5)  # y-range of the gap in the wall x in [3.8, 4.2]
# At a 1 cm motion-check step, the 1 cm dense check below revisits the points OMPL checked.
FINE = PlannerConfig(check_resolution_m=0.01)
FAST = dataclasses.replace(FINE, iterations=400)


def door_wall_valid(x: float, y: float) -> bool:
    """A vertical wall across the room with a door gap."""
    return not (3.8 <= x <= 4.2 and not DOOR[0] <= y <= DOOR[1])


def centre_block_valid(x: float, y: float) -> bool:
    """An open room with a 2 m x 2 m block in the middle."""
    return not (3.0 <= x <= 5.0 and 3.0 <= y <= 5.0)


def enclosed_goal_valid(x: float, y: float) -> bool:
    """A closed square ring around (6, 6)."""
    return not 0.5 <= max(abs(x - 6.0), abs(y - 6.0)) <= 0.8


def assert_densely_valid(path: np.ndarray, is_valid, step: float = 0.01) -> None:
    """Checks every segment of ``path`` at least every ``step`` metres."""
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(np.linalg.norm(b - a) / step))
        for t in np.linspace(0.0, 1.0, n + 1):
            x, y = a + t * (b - a)
            assert is_valid(x, y), f"({x:.4f}, {y:.4f}) on segment {a} -> {b} is invalid"


def door_path(seed: int, config: PlannerConfig = FINE) -> np.ndarray:
    return plan_path(door_wall_valid, ROOM, (1.0, 1.0), (7.0, 1.5), seed, config)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_plans_through_the_door(seed: int) -> None:
    path = door_path(seed)

    assert path.dtype == np.float64 and path.ndim == 2 and path.shape[1] == 2
    assert path[0].tolist() == [1.0, 1.0] and path[-1].tolist() == [7.0, 1.5]
    assert_densely_valid(path, door_wall_valid)
    assert len(path) > 2  # the straight line is blocked


def test_default_resolution_cuts_corners_by_at_most_half_a_step() -> None:
    config = PlannerConfig()
    paths = [door_path(seed, config) for seed in range(20)]

    worst = 0.0
    for path in paths:
        for a, b in itertools.pairwise(path):
            n = max(1, math.ceil(np.linalg.norm(b - a) / 0.001))
            for x, y in a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a):
                if not door_wall_valid(x, y):
                    depth = min(x - 3.8, 4.2 - x, abs(y - DOOR[0]), abs(y - DOOR[1]))
                    worst = max(worst, depth)
    assert worst <= config.check_resolution_m / 2


def test_same_seed_same_path_interleaved() -> None:
    first, second, again = door_path(1), door_path(2), door_path(1)

    assert first.tobytes() == again.tobytes()
    assert first.tobytes() != second.tobytes()


def test_restores_the_ompl_log_level() -> None:
    previous = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_WARN)
    try:
        door_path(0)
        assert ou.getLogLevel() == ou.LOG_WARN
    finally:
        ou.setLogLevel(previous)


def test_same_bytes_in_a_fresh_process_without_output() -> None:
    script = "from test_rrt_star import door_path\nfor seed in (1, 2, 1):\n    print(door_path(seed).tobytes().hex())\n"
    here = Path(__file__).resolve().parent
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(here), str(here.parents[1])])}
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True)

    assert result.stderr == ""
    assert result.stdout.split() == [door_path(seed).tobytes().hex() for seed in (1, 2, 1)]


def test_different_seeds_take_both_sides_of_the_block() -> None:
    paths = [plan_path(centre_block_valid, ROOM, (1.0, 4.0), (7.0, 4.0), seed, FAST) for seed in range(8)]

    sides = {bool(np.mean(path[1:-1, 1]) > 4.0) for path in paths}
    assert sides == {True, False}
    assert len({path.tobytes() for path in paths}) > 1
    for path in paths:
        assert_densely_valid(path, centre_block_valid)


def test_stops_after_min_iterations_once_a_path_exists() -> None:
    config = dataclasses.replace(FINE, iterations=10**6, min_iterations=300, time_limit_s=30.0)
    started = time.perf_counter()
    path = plan_path(door_wall_valid, ROOM, (1.0, 1.0), (7.0, 7.0), 0, config)

    assert time.perf_counter() - started < 10.0  # a 1e6-iteration budget would take minutes
    assert_densely_valid(path, door_wall_valid)


def test_time_guard_stops_a_huge_budget() -> None:
    config = dataclasses.replace(FINE, iterations=10**9, min_iterations=10**9, time_limit_s=0.1)
    started = time.perf_counter()
    path = plan_path(centre_block_valid, ROOM, (1.0, 4.0), (7.0, 4.0), 0, config)

    assert time.perf_counter() - started < 5.0  # generous: the machine is shared
    assert path[-1].tolist() == [7.0, 4.0]
    assert_densely_valid(path, centre_block_valid)


def test_unreachable_goal_raises_path_not_found() -> None:
    with pytest.raises(PathNotFound):
        plan_path(enclosed_goal_valid, ROOM, (1.0, 1.0), (6.0, 6.0), 0, FAST)


@pytest.mark.parametrize(
    ("start", "goal", "match"),
    [
        ((4.0, 1.0), (7.0, 7.0), "start"),  # inside the wall
        ((-0.5, 1.0), (7.0, 7.0), "start"),  # outside the bounds
        ((1.0, 1.0), (4.0, 7.0), "goal"),
        ((1.0, 1.0), (7.0, 9.0), "goal"),
        ((1.0, float("nan")), (7.0, 7.0), "start"),
    ],
)
def test_bad_start_or_goal_raises_value_error(start, goal, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        plan_path(door_wall_valid, ROOM, start, goal, 0)


@pytest.mark.parametrize("bounds", [(0.0, 8.0, 0.0), (8.0, 0.0, 0.0, 8.0)])
def test_bad_bounds_raise_value_error(bounds) -> None:
    with pytest.raises(ValueError, match="bounds"):
        plan_path(door_wall_valid, bounds, (1.0, 1.0), (7.0, 7.0), 0)


def test_negative_seed_raises_value_error() -> None:
    with pytest.raises(ValueError, match="seed"):
        plan_path(door_wall_valid, ROOM, (1.0, 1.0), (7.0, 7.0), -1)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("iterations", 0),
        ("iterations", 2.5),
        ("time_limit_s", 0.0),
        ("range_m", -0.5),
        ("goal_bias", 1.0),
        ("goal_bias", -0.1),
        ("check_resolution_m", 0.0),
        ("subgoal_spacing_m", float("nan")),
    ],
)
def test_bad_config_raises_value_error_naming_the_field(field: str, value) -> None:
    with pytest.raises(ValueError, match=field):
        PlannerConfig(**{field: value})


def test_config_is_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        PlannerConfig().iterations = 5  # type: ignore[misc]


def test_split_path_inserts_even_points() -> None:
    path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 0.5], [3.0, 2.5]])

    subgoals = split_path(path, 1.0)

    expected = [[1, 0], [2, 0], [3, 0], [3, 0.5], [3, 1.5], [3, 2.5]]
    np.testing.assert_allclose(subgoals, expected, atol=1e-12)


@pytest.mark.parametrize("spacing", [0.3, 1.0, 2.5])
def test_split_path_of_a_planned_path(spacing: float) -> None:
    path = door_path(0)

    subgoals = split_path(path, spacing)

    assert subgoals.shape[1] == 2 and subgoals.dtype == np.float64
    assert subgoals[-1].tobytes() == path[-1].tobytes()
    assert not np.array_equal(subgoals[0], path[0])
    steps = np.linalg.norm(np.diff(np.vstack([path[:1], subgoals]), axis=0), axis=1)
    assert steps.max() <= spacing + 1e-9
    kept = {p.tobytes() for p in subgoals}
    assert all(vertex.tobytes() in kept for vertex in path[1:])
    assert len(subgoals) == sum(max(1, math.ceil(np.linalg.norm(b - a) / spacing)) for a, b in itertools.pairwise(path))


@pytest.mark.parametrize("spacing", [0.0, -1.0, float("nan"), float("inf")])
def test_split_path_rejects_bad_spacing(spacing: float) -> None:
    with pytest.raises(ValueError, match="max_spacing"):
        split_path(np.array([[0.0, 0.0], [1.0, 0.0]]), spacing)


@pytest.mark.parametrize(
    "path",
    [np.zeros(4), np.zeros((1, 2)), np.zeros((3, 3)), np.array([[0, 0], [np.nan, 1]])],
)
def test_split_path_rejects_bad_paths(path: np.ndarray) -> None:
    with pytest.raises(ValueError, match="path"):
        split_path(path, 1.0)
