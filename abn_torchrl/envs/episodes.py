"""Episodes: a layout, a start and goal in free space, and the RRT* path whose nodes are the sub-goals."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from abn_torchrl.envs.clutter import ClutterPlacer, Walker
from abn_torchrl.planning import PathNotFound, PlannerConfig, plan_path, split_path
from abn_torchrl.scene.geometry import ClearanceMap, Footprints
from abn_torchrl.scene.layout import Furniture, Layout, items_footprints


class EpisodeError(RuntimeError):
    """No episode could be drawn in a home within the sampler's tries."""


class World:
    """A layout with its collision footprints (for the robot's height) and clearance grid."""

    def __init__(self, layout: Layout, robot_height: float) -> None:
        self.layout = layout
        self.robot_height = robot_height
        self.footprints: Footprints = layout.footprints(height=robot_height)

    def with_clutter(self, clutter: tuple[Furniture, ...]) -> World:
        """This world with unmapped ``clutter`` added (collisions and pictures include it)."""
        return World(dataclasses.replace(self.layout, clutter=clutter), self.robot_height) if clutter else self

    def clutter_clearance(self, points: np.ndarray) -> np.ndarray:
        """Distance from each point to the nearest clutter item (inf without clutter)."""
        if not self.layout.clutter:
            return np.full(len(np.asarray(points).reshape(-1, 2)), np.inf)
        return items_footprints(self.layout.clutter, self.robot_height).clearance(points)

    @cached_property
    def clearance_map(self) -> ClearanceMap:
        return ClearanceMap(self.footprints, self.layout.bounds)

    def clearance(self, points: np.ndarray) -> np.ndarray:
        return self.footprints.clearance(points)


@dataclass(frozen=True)
class Episode:
    """One navigation task: ``start`` (x, y, yaw), ``goal`` (x, y), RRT* ``path`` (N, 2) and ``subgoals`` (M, 2).

    ``world`` is where the robot drives and what it sees, clutter included; the path was planned
    on the map without the clutter. ``subgoal_reach`` (M,): per sub-goal, how far from it the
    nearest point is where the robot fits (0 unless clutter covers it). ``home`` is ``world`` without
    the clutter (the sampler's world, whose clearance grid is cached per home; the sampler always sets it).
    ``map`` is the world the path was planned on, what the robot believes: ``home`` unless the episode's
    furniture was shifted away from a nominal layout that the robot plans on (the real proxy). ``walkers``: the
    persons who walk during the episode (``clutter.walkers``), the last items of ``world``'s clutter, there where
    the episode starts them."""

    world: World
    start: tuple[float, float, float]
    goal: tuple[float, float]
    path: np.ndarray
    subgoals: np.ndarray
    subgoal_reach: np.ndarray | None = None
    home: World | None = None
    map: World | None = None
    walkers: tuple[Walker, ...] = ()

    @cached_property
    def fixed_world(self) -> World:
        """``world`` without the walkers: what stands still for the whole episode."""
        if not self.walkers:
            return self.world
        return self.home.with_clutter(self.world.layout.clutter[: -len(self.walkers)])

    @property
    def walks(self) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        """The walkers' ways (a, b), as the top-down maps draw them."""
        return [(walker.a, walker.b) for walker in self.walkers]


@dataclass(frozen=True)
class EpisodeSampler:
    """Draws episodes: free start and goal at least ``min_goal_distance`` apart, planned in the map
    inflated by ``robot_radius + planning_margin``; an unplannable draw is redrawn (``max_tries``).

    By default the map is the episode's world. Given ``plan_world`` (the map the robot believes,
    e.g. the nominal layout of a shifted world), start, goal and path come from that map, and a
    start that is not free (``robot_radius``) in the episode's world is redrawn too.

    Given ``clutter``, each planned episode then gets its unmapped items; a draw for which no
    valid clutter is found is redrawn."""

    robot_radius: float
    planning_margin: float
    min_goal_distance: float
    planner: PlannerConfig
    clutter: ClutterPlacer | None = None
    max_tries: int = 20

    @property
    def inflation(self) -> float:
        return self.robot_radius + self.planning_margin

    def sample(self, world: World, rng: np.random.Generator, plan_world: World | None = None) -> Episode:
        plan_world = plan_world or world
        layout, cmap = plan_world.layout, plan_world.clearance_map
        failures = []
        for _ in range(self.max_tries):
            start = layout.start or (*self._free_point(plan_world, rng), float(rng.uniform(-math.pi, math.pi)))
            if world.clearance(np.array(start[:2]))[0] < self.robot_radius:
                failures.append(f"start {tuple(start[:2])} is not free in the episode's layout")
                continue
            goal = layout.goal
            if goal is None:
                goal = self._free_point(plan_world, rng, away_from=start[:2])
            try:
                path = plan_path(
                    lambda x, y: cmap.clearance_at(x, y) >= self.inflation,
                    layout.bounds,
                    start[:2],
                    goal,
                    seed=int(rng.integers(2**31 - 1)),
                    config=self.planner,
                )
            except (PathNotFound, ValueError) as err:
                failures.append(str(err))
                continue
            subgoals = split_path(path, self.planner.subgoal_spacing_m)
            cluttered, reach, walkers = world, np.zeros(len(subgoals)), ()
            if self.clutter is not None:
                walkers = self.clutter.place_walkers(world.layout, path, start, goal, rng)
                if walkers is None:
                    failures.append("no room for the walkers across this path")
                    continue
                items = self.clutter.place(world.layout, world.clearance_map, path, start, goal, rng, walkers)
                if items is None:
                    failures.append("no valid clutter for this path")
                    continue
                reach = self.clutter.subgoal_reach(world.clearance_map, items, subgoals)
                cluttered = world.with_clutter(items + tuple(walker.at(0.0) for walker in walkers))
            start, goal = tuple(map(float, start)), tuple(map(float, goal))
            return Episode(cluttered, start, goal, path, subgoals, reach, home=world, map=plan_world, walkers=walkers)
        raise EpisodeError(
            f"layout {layout.name!r}: no plannable start/goal pair in {self.max_tries} tries "
            f"(robot radius {self.robot_radius} m + margin {self.planning_margin} m); last errors: {failures[-3:]}"
        )

    def _free_point(
        self, world: World, rng: np.random.Generator, away_from: tuple[float, float] | None = None
    ) -> tuple[float, float]:
        xmin, xmax, ymin, ymax = world.layout.bounds
        for _ in range(10_000):
            x, y = float(rng.uniform(xmin, xmax)), float(rng.uniform(ymin, ymax))
            if world.clearance_map.clearance_at(x, y) < self.inflation:
                continue
            if away_from is not None and math.dist((x, y), away_from) < self.min_goal_distance:
                continue
            if world.clearance(np.array([x, y]))[0] >= self.inflation:
                return x, y
        raise EpisodeError(
            f"layout {world.layout.name!r}: found no free point with clearance {self.inflation:.2f} m"
            + (f" at least {self.min_goal_distance} m from the start" if away_from else "")
        )
