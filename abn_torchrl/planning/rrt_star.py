"""Reproducible 2-D RRT* path planning with OMPL, and sub-goal splitting of the result."""

from __future__ import annotations

import math
import operator
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

__all__ = ["PathNotFound", "PlannerConfig", "plan_path", "split_path"]

# OMPL seeds every RNG it constructs from one process-wide seed generator; the lock keeps
# concurrent calls from drawing from it in an interleaved, non-reproducible order.
_OMPL_LOCK = threading.Lock()
# Largest seed whose std::ranlux24_base seeding (mod 2147483563, 0 remapped) stays injective.
_MAX_OMPL_SEED = 2_147_483_562


@dataclass(frozen=True)
class PlannerConfig:
    """Settings of :func:`plan_path`.

    Attributes:
        iterations: RRT* iteration budget; with ``min_iterations`` the reproducible stop condition.
        min_iterations: Once an exact path exists, RRT* stops after this many iterations in all
            (it keeps improving the path until then); without a path it runs up to ``iterations``.
        time_limit_s: Wall-clock guard; a run stopped by it is not reproducible.
        range_m: Maximum RRT* edge length in metres.
        goal_bias: Probability of sampling the goal, in [0, 1).
        check_resolution_m: Step in metres at which motions are checked for validity.
        subgoal_spacing_m: Maximum distance between consecutive sub-goals (see :func:`split_path`).
    """

    iterations: int = 5000
    min_iterations: int = 400
    time_limit_s: float = 2.0
    range_m: float = 0.5
    goal_bias: float = 0.05
    check_resolution_m: float = 0.02
    subgoal_spacing_m: float = 1.0

    def __post_init__(self) -> None:
        """Validates the fields.

        Raises:
            ValueError: If a field is out of range; the message names the field.
        """
        iterations = self.iterations
        is_int = isinstance(iterations, (int, np.integer)) and not isinstance(iterations, bool)
        if not is_int or iterations <= 0:
            raise ValueError(f"iterations must be a positive int, got {iterations!r}")
        if not isinstance(self.min_iterations, (int, np.integer)) or not 0 < self.min_iterations <= iterations:
            raise ValueError(f"min_iterations must be an int in (0, iterations], got {self.min_iterations!r}")
        if not 0.0 <= self.goal_bias < 1.0:
            raise ValueError(f"goal_bias must be in [0, 1), got {self.goal_bias!r}")
        for field in fields(self):
            if field.name in ("iterations", "min_iterations", "goal_bias"):
                continue
            value = getattr(self, field.name)
            if not value > 0.0:
                raise ValueError(f"{field.name} must be positive, got {value!r}")


class PathNotFound(RuntimeError):
    """Raised when RRT* finds no exact solution within its budget."""


def plan_path(
    is_valid: Callable[[float, float], bool],
    bounds: Sequence[float],
    start: Sequence[float],
    goal: Sequence[float],
    seed: int,
    config: PlannerConfig = PlannerConfig(),
) -> np.ndarray:
    """Plans a collision-free 2-D path with OMPL's RRT* and simplifies it.

    RRT* runs until it has an exact path and ``config.min_iterations`` iterations (it keeps
    improving the path after the first solution), or up to ``config.iterations`` without one,
    unless ``config.time_limit_s`` expires first. The result depends only on the
    arguments: the same seed gives a byte-identical path in any process and any call order.
    OMPL's logging is silenced during the call.

    ``is_valid`` is only asked at points ``config.check_resolution_m`` apart along each
    segment, so a segment may cut an obstacle corner by up to half that step between two
    checked points; plan on a map inflated by that much more than the collision map if
    that matters.

    Args:
        is_valid: ``is_valid(x, y)`` is True where the robot centre may be.
        bounds: ``(xmin, xmax, ymin, ymax)`` of the planning space.
        start: Start ``(x, y)``.
        goal: Goal ``(x, y)``.
        seed: Non-negative random seed.
        config: Planner settings.

    Returns:
        float64 array ``(N, 2)``, N >= 2, whose first row is ``start`` and last row ``goal``.

    Raises:
        ValueError: If the bounds or seed are malformed, or start or goal is outside the
            bounds or invalid.
        PathNotFound: If no exact solution was found.
    """
    xmin, xmax, ymin, ymax = _bounds(bounds)
    seed = operator.index(seed)
    if seed < 0:
        raise ValueError(f"seed must be non-negative, got {seed}")
    endpoints = {"start": _point("start", start), "goal": _point("goal", goal)}
    for name, (x, y) in endpoints.items():
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            raise ValueError(f"{name} ({x}, {y}) is outside the bounds {(xmin, xmax, ymin, ymax)}")
        if not is_valid(x, y):
            raise ValueError(f"{name} ({x}, {y}) is not a valid state (is_valid returned False)")

    with _OMPL_LOCK:
        log_level = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_NONE)  # also hides "Random number generation already started"
        try:
            # Re-seeding the seed generator (which OMPL does even when it complains) makes
            # every RNG built below (planner, samplers, nearest neighbours, simplifier)
            # start from the same state on every call.
            ou.RNG.setSeed(seed % _MAX_OMPL_SEED + 1)
            path = _solve(is_valid, (xmin, xmax, ymin, ymax), *endpoints.values(), config)
        finally:
            ou.setLogLevel(log_level)
    # The exact solution reaches the goal within machine epsilon; pin both ends exactly.
    path[0], path[-1] = endpoints["start"], endpoints["goal"]
    return path


def split_path(path: np.ndarray, max_spacing: float) -> np.ndarray:
    """Turns a path into sub-goals at most ``max_spacing`` apart.

    Each segment is divided evenly into the fewest pieces no longer than ``max_spacing``.

    Args:
        path: ``(N, 2)`` path, N >= 2, starting at the current position.
        max_spacing: Maximum distance between consecutive points, starting from ``path[0]``.

    Returns:
        float64 array ``(M, 2)``: all vertices after ``path[0]`` (bit-exact) with the inserted
        points; ``path[0]`` is excluded and the last row is ``path[-1]``.

    Raises:
        ValueError: If ``max_spacing`` is not positive or ``path`` is not a finite ``(N, 2)``
            array with N >= 2.
    """
    if not max_spacing > 0.0 or not math.isfinite(max_spacing):
        raise ValueError(f"max_spacing must be positive and finite, got {max_spacing!r}")
    path = np.asarray(path, dtype=np.float64)
    if path.ndim != 2 or path.shape[0] < 2 or path.shape[1] != 2:
        raise ValueError(f"path must have shape (N >= 2, 2), got {path.shape}")
    if not np.isfinite(path).all():
        raise ValueError("path must be finite")
    deltas = np.diff(path, axis=0)
    lengths = np.hypot(deltas[:, 0], deltas[:, 1])
    pieces = np.maximum(1, np.ceil(lengths / max_spacing)).astype(np.int64)
    segment = np.repeat(np.arange(len(deltas)), pieces)
    ends = np.cumsum(pieces)
    step = np.arange(ends[-1]) - np.repeat(ends - pieces, pieces) + 1
    points = path[segment] + deltas[segment] * (step / pieces[segment])[:, None]
    points[ends - 1] = path[1:]
    return points


def _solve(
    is_valid: Callable[[float, float], bool],
    bounds: tuple[float, float, float, float],
    start: tuple[float, float],
    goal: tuple[float, float],
    config: PlannerConfig,
) -> np.ndarray:
    """Runs RRT* plus simplification; the caller holds the lock and has seeded OMPL."""
    space = ob.RealVectorStateSpace(2)
    ompl_bounds = ob.RealVectorBounds(2)
    for axis, (low, high) in enumerate((bounds[:2], bounds[2:])):
        ompl_bounds.setLow(axis, low)
        ompl_bounds.setHigh(axis, high)
    space.setBounds(ompl_bounds)

    setup = og.SimpleSetup(space)
    setup.setStateValidityChecker(lambda state: bool(is_valid(state[0], state[1])))
    space_info = setup.getSpaceInformation()
    space_info.setStateValidityCheckingResolution(min(1.0, config.check_resolution_m / space.getMaximumExtent()))
    ompl_start, ompl_goal = space.allocState(), space.allocState()
    for state, (x, y) in ((ompl_start, start), (ompl_goal, goal)):
        state[0], state[1] = x, y
    setup.setStartAndGoalStates(ompl_start, ompl_goal)

    planner = og.RRTstar(space_info)
    planner.setRange(config.range_m)
    planner.setGoalBias(config.goal_bias)
    setup.setPlanner(planner)

    deadline = time.perf_counter() + config.time_limit_s

    def done() -> bool:
        n = planner.numIterations()
        if n >= config.iterations or time.perf_counter() >= deadline:
            return True
        # RRT* publishes its path only when solve() returns; a finite best cost means it has one.
        return n >= config.min_iterations and math.isfinite(planner.bestCost().value())

    setup.solve(ob.PlannerTerminationCondition(done))
    if not setup.haveExactSolutionPath():
        raise PathNotFound(f"RRT* found no exact path from {start} to {goal} in {planner.numIterations()} iterations")
    setup.simplifySolution()
    solution = setup.getSolutionPath()
    states = (solution.getState(i) for i in range(solution.getStateCount()))
    return np.array([(state[0], state[1]) for state in states], dtype=np.float64)


def _bounds(bounds: Sequence[float]) -> tuple[float, float, float, float]:
    """Checks ``(xmin, xmax, ymin, ymax)`` and returns it as floats."""
    values = np.asarray(bounds, dtype=np.float64)
    if values.shape != (4,) or not np.isfinite(values).all():
        raise ValueError(f"bounds must be 4 finite numbers (xmin, xmax, ymin, ymax), got {bounds}")
    xmin, xmax, ymin, ymax = (float(v) for v in values)
    if not (xmin < xmax and ymin < ymax):
        raise ValueError(f"bounds must satisfy xmin < xmax and ymin < ymax, got {bounds}")
    return xmin, xmax, ymin, ymax


def _point(name: str, point: Sequence[float]) -> tuple[float, float]:
    """Checks an ``(x, y)`` point and returns it as floats."""
    values = np.asarray(point, dtype=np.float64)
    if values.shape != (2,) or not np.isfinite(values).all():
        raise ValueError(f"{name} must be 2 finite numbers (x, y), got {point!r}")
    return float(values[0]), float(values[1])
