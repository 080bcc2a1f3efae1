"""Scripted drivers: the sub-goal follower (blind; the paper's map alone), the oracle (privileged: it
plans on the true map, clutter included), two that know the map plus the clutter items their camera has
seen: the replanner (RRT* again at each sighting) and the geodesic teacher (an action for any pose), and
the occupancy replanner, which has no detector: it adds to the map what its camera's geometry hit."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np
import torch
from scipy.ndimage import distance_transform_edt
from tensordict import TensorDictBase
from torchrl.envs import EnvBase

from abn_torchrl.envs.core import FORWARD, TURN_LEFT, TURN_RIGHT, HomeNavCore
from abn_torchrl.envs.counterfactual import clutter_masks
from abn_torchrl.envs.episodes import Episode
from abn_torchrl.envs.evaluation import base_env, rollout_episode
from abn_torchrl.envs.geodesic import GeodesicDistance
from abn_torchrl.planning import PathNotFound, plan_path
from abn_torchrl.scene.geometry import ClearanceMap

# The scripted rows of Table I and what each reads besides the map: nothing, the camera's entity ids, or the
# 3-D points of its pixels (noise-free depth geometry)
BASELINE_INPUTS = {"follower": "blind", "oracle": "blind", "replanner": "entity_ids", "geodesic": "entity_ids",
                   "occupancy": "points"}  # fmt: skip
BASELINES = tuple(BASELINE_INPUTS)
ORACLE_MARGINS_M = (0.15, 0.1, 0.06)  # clearance beyond the robot radius, widest first


def _steer(angle: torch.Tensor, tolerance: float) -> torch.Tensor:
    """Forward where ``angle`` (to the target, positive left) is within ``tolerance``, else turn toward it."""
    action = torch.full_like(angle, FORWARD, dtype=torch.int64)
    action[angle > tolerance] = TURN_LEFT
    action[angle < -tolerance] = TURN_RIGHT
    return action


class SubgoalFollower:
    """Policy over ``"subgoal"`` that writes ``"action"``: forward when the sub-goal lies within
    ``tolerance_deg`` of the heading, otherwise turn toward it. Works on single or batched tensordicts."""

    def __init__(self, tolerance_deg: float) -> None:
        self.tolerance = math.radians(tolerance_deg)

    def __call__(self, tensordict: TensorDictBase) -> TensorDictBase:
        tensordict.set("action", _steer(tensordict.get("subgoal")[..., 0], self.tolerance))
        return tensordict


def clear_path(
    clearance: ClearanceMap, bounds, start, goal, robot_radius: float, margins=ORACLE_MARGINS_M, seed: int = 0
) -> np.ndarray | None:
    """An RRT* path from ``start`` to ``goal`` on the grid ``clearance`` with the widest clearance beyond
    ``robot_radius`` of ``margins`` that has one; None if none has."""
    for margin in margins:
        inflation = robot_radius + margin
        try:
            return plan_path(lambda x, y, r=inflation: clearance.clearance_at(x, y) >= r, bounds, start, goal, seed)
        except (PathNotFound, ValueError):
            continue
    return None


def true_map_path(episode: Episode, robot_radius: float, seed: int = 0) -> np.ndarray | None:
    """The oracle's path: from the episode's start to its goal on the true map of what stands (clutter included;
    walkers, who wait for the robot, have no fixed place to plan around)."""
    world = episode.fixed_world
    start, goal = episode.start[:2], episode.goal
    return clear_path(world.clearance_map, world.layout.bounds, start, goal, robot_radius, seed=seed)


class _WaypointDriver(ABC):
    """Drives a planned path's points (turn toward the first one farther than ``reach_m``, then forward);
    without a path, the sub-goal follower. Subclasses plan in :meth:`_plan`, called at each step with
    whether the episode is new; it returns new waypoints, or None to keep the current ones. One env, unbatched."""

    def __init__(self, env: EnvBase, tolerance_deg: float, reach_m: float = 0.2) -> None:
        self.nav = base_env(env)
        self.tolerance = math.radians(tolerance_deg)
        self.reach = reach_m
        self._fallback = SubgoalFollower(tolerance_deg)
        self._episode: Episode | None = None
        self._waypoints: np.ndarray | None = None
        self._target = 1

    @abstractmethod
    def _plan(self, episode: Episode, new_episode: bool) -> np.ndarray | None: ...

    def __call__(self, tensordict: TensorDictBase) -> TensorDictBase:
        episode = self.nav.episode
        new_episode = episode is not self._episode
        if new_episode:
            self._episode, self._waypoints = episode, None
        waypoints = self._plan(episode, new_episode)
        if waypoints is not None:
            self._waypoints, self._target = waypoints, 1
        if self._waypoints is None:
            return self._fallback(tensordict)
        x, y, yaw = tensordict.get("pose").tolist()
        while self._target < len(self._waypoints) - 1 and math.dist((x, y), self._waypoints[self._target]) < self.reach:
            self._target += 1
        tx, ty = self._waypoints[self._target]
        angle = math.remainder(math.atan2(ty - y, tx - x) - yaw, 2 * math.pi)
        tensordict.set("action", _steer(torch.tensor(angle), self.tolerance))
        return tensordict


class OracleFollower(_WaypointDriver):
    """A privileged upper bound: at each episode's first step it plans on the true map (what a robot
    that knew the clutter would drive, :func:`true_map_path`), then follows that path. Reads ``"pose"``."""

    def _plan(self, episode: Episode, new_episode: bool) -> np.ndarray | None:
        return true_map_path(episode, self.nav.config.robot_radius) if new_episode else None


class SeenClutter:
    """The clutter items the camera has seen this episode: an item counts once ``min_pixels`` of its pixels
    nearer than ``sight_m`` are in a view (the segmentation's entity ids,
    :func:`~abn_torchrl.envs.counterfactual.clutter_masks`). What a driver that knows the map and remembers
    its views knows, and no more."""

    def __init__(self, sight_m: float = 3.0, min_pixels: int = 8) -> None:
        self.sight_m, self.min_pixels = sight_m, min_pixels
        self.items: set[int] = set()
        self._grid: ClearanceMap | None = None

    def reset(self) -> None:
        """A new episode: nothing seen."""
        self.items, self._grid = set(), None

    def look(self, core: HomeNavCore) -> bool:
        """Add the items in the current view; whether one was new."""
        masks = clutter_masks(core, self.sight_m)
        sighted = {i for i, mask in enumerate(masks) if int(mask.sum()) >= self.min_pixels} - self.items
        self.items |= sighted
        if sighted:
            self._grid = None
        return bool(sighted)

    def clearance_map(self, core: HomeNavCore) -> ClearanceMap:
        """The clearance grid of the episode's map with the seen items added, a walker where it stood when the grid
        was built (kept until one more is seen)."""
        if self._grid is None:
            episode = core.episode
            home = episode.map.clearance_map
            clutter = core.layout_now.clutter  # a walker where it is now
            items = [clutter[i] for i in sorted(self.items)]
            self._grid = home.with_values(core.sampler.clutter.true_clearance(home, items)) if items else home
        return self._grid


class _SightingReplanner(_WaypointDriver):
    """Plans on the map plus what ``self._seen`` (:class:`SeenClutter` or :class:`SeenOccupancy`) holds, at the
    episode's start and again from where it stands after a new sighting, unless :meth:`_keeps_path`; first
    with the oracle's margins, then with the robot's bare radius (it may stand close to what it has just seen)."""

    _seen: SeenClutter | SeenOccupancy

    def _plan(self, episode: Episode, new_episode: bool) -> np.ndarray | None:
        core = self.nav.core
        if new_episode:
            self._seen.reset()
        if not (self._seen.look(core) or new_episode):
            return None
        grid, radius = self._seen.clearance_map(core), self.nav.config.robot_radius
        if not new_episode and self._waypoints is not None and self._keeps_path(grid, radius):
            return None
        return clear_path(grid, grid.bounds, core.pose[:2], episode.goal, radius, (*ORACLE_MARGINS_M, 0.0))

    def _keeps_path(self, grid: ClearanceMap, radius: float) -> bool:
        """Whether the current path stands after a sighting (by default never: it plans again)."""
        return False


class Replanner(_SightingReplanner):
    """A classical navigation stack with a perfect detector: it plans on the map plus the clutter items
    its camera has seen this episode (:class:`SeenClutter`), and plans again from where it stands whenever
    it sees another. It knows no more than a camera agent could have seen, so it is a teacher an agent with
    a memory can imitate. Reads ``"pose"``; renders the entity ids once per step."""

    def __init__(self, env: EnvBase, tolerance_deg: float, sight_m: float = 3.0, min_pixels: int = 8) -> None:
        super().__init__(env, tolerance_deg)
        self._seen = SeenClutter(sight_m, min_pixels)

    @property
    def seen(self) -> set[int]:
        """Indices (in ``episode.world.layout.clutter``) of the items seen this episode."""
        return self._seen.items


class SeenOccupancy:
    """What the camera's geometry has shown this episode that the map lacks: the world points of each
    view's pixels within ``sight_m`` of the robot and between ``min_height`` and the robot's height (what
    :class:`~abn_torchrl.envs.obstacle_memory.ObstacleMemory` keeps), marked on the clearance grid of the
    episode's map where that has no obstacle within ``mapped_m``. No detector and no entity ids: furniture
    that stands elsewhere than the map says counts too. The clearance grid is the map's, with the distance
    to the nearest marked cell where that is smaller (a depth camera's occupancy map on top of the known map)."""

    def __init__(self, sight_m: float = 3.0, min_height: float = 0.03, mapped_m: float = 0.05) -> None:
        self.sight_m, self.min_height, self.mapped_m = sight_m, min_height, mapped_m
        self.occupied: np.ndarray | None = None
        self._grid: ClearanceMap | None = None

    def reset(self) -> None:
        """A new episode: nothing seen."""
        self.occupied, self._grid = None, None

    def look(self, core: HomeNavCore) -> bool:
        """Mark the unmapped cells the current view hits; whether one was new."""
        home = core.episode.map.clearance_map
        if self.occupied is None:
            self.occupied = np.zeros(home.values.shape, dtype=bool)
        core.renderer.entity_view(core.pose)  # the picture world_points reads (the kept one if already taken)
        points = core.renderer.world_points()
        x, y, _ = core.pose
        near = np.hypot(points[:, 0] - x, points[:, 1] - y) < self.sight_m
        solid = (points[:, 2] > self.min_height) & (points[:, 2] < core.config.robot_height)
        rows, cols, inside = home.cells(points[near & solid, :2])
        rows, cols = rows[inside], cols[inside]
        unmapped = home.values[rows, cols] > self.mapped_m
        new = ~self.occupied[rows[unmapped], cols[unmapped]]
        if not new.any():
            return False
        self.occupied[rows[unmapped], cols[unmapped]] = True
        self._grid = None
        return True

    def clearance_map(self, core: HomeNavCore) -> ClearanceMap:
        """The map's clearance grid with the marked cells added (kept until another is marked)."""
        home = core.episode.map.clearance_map
        if self._grid is None:
            if self.occupied is None or not self.occupied.any():
                self._grid = home
            else:
                seen = distance_transform_edt(~self.occupied, sampling=home.resolution)
                self._grid = home.with_values(np.minimum(home.values, seen))
        return self._grid


class OccupancyReplanner(_SightingReplanner):
    """A classical navigation stack without a detector: it plans on the map plus the cells its camera's
    geometry hit where the map has nothing (:class:`SeenOccupancy`), and plans again from where it stands
    when a newly marked cell leaves the path ahead less than the oracle's narrowest margin (6 cm) beyond the
    robot's radius. What a robot with a
    noise-free depth camera, a map and exact odometry does with RRT*. Reads ``"pose"``; renders the
    geometry once per step."""

    def __init__(self, env: EnvBase, tolerance_deg: float, sight_m: float = 3.0) -> None:
        super().__init__(env, tolerance_deg)
        self._seen = SeenOccupancy(sight_m)

    @property
    def occupied(self) -> np.ndarray | None:
        """The cells of the map's clearance grid marked this episode (rows y, columns x), None before a view."""
        return self._seen.occupied

    def _keeps_path(self, grid: ClearanceMap, radius: float) -> bool:
        """Whether the rest of the current path (from the robot) still keeps the oracle's narrowest margin
        beyond ``radius`` from everything on ``grid``, checked every grid cell along it."""
        ahead = np.vstack([self.nav.core.pose[:2], self._waypoints[self._target :]])
        along = np.vstack([np.linspace(a, b, math.ceil(math.dist(a, b) / grid.resolution) + 1)
                           for a, b in zip(ahead[:-1], ahead[1:], strict=True)])  # fmt: skip
        return bool(grid.clearance_at_points(along).min() >= radius + ORACLE_MARGINS_M[-1])


class GeodesicTeacher:
    """An action for any pose: one step along the shortest path to the goal on the map plus the clutter
    seen so far (:class:`SeenClutter`), as Habitat's ``ShortestPathFollower`` does on its known map. Of the
    headings up to half a revolution of turns away (and the current one), the teacher takes the one whose
    forward step lands nearest the goal by geodesic distance, and turns toward it, or drives if it is the
    current one.
    The distances keep ``margin_m`` beyond the robot radius (the bare radius where the robot stands closer).
    With ``forward_tolerance_m`` it drives on while the current heading's step lands within that much of the best
    one's: among 16 headings the current one is rarely the exact best, so without it the teacher re-aims at
    nearly every step, one good driver's arbitrary choice among equally good ones.

    Unlike the path followers it needs no path from the episode's start, so it labels the states an agent
    drives into (DAgger's expert, Ross et al. 2011); it recomputes its distance field (one Dijkstra) when
    it sees a new item. Reads the env's state; one env, unbatched."""

    def __init__(self, env: EnvBase, margin_m: float = 0.06, sight_m: float = 3.0, min_pixels: int = 8,
                 forward_tolerance_m: float = 0.0) -> None:  # fmt: skip
        if not forward_tolerance_m >= 0:
            raise ValueError(f"forward_tolerance_m must be >= 0, got {forward_tolerance_m!r}")
        self.nav = base_env(env)
        self.margin, self.forward_tolerance = margin_m, forward_tolerance_m
        self._seen = SeenClutter(sight_m, min_pixels)
        self._episode: Episode | None = None
        self._fields: dict[float, tuple[GeodesicDistance, np.ndarray]] = {}

    def _field(self, grid: ClearanceMap, margin: float) -> tuple[GeodesicDistance, np.ndarray]:
        if margin not in self._fields:
            cfg = self.nav.config
            geodesic = GeodesicDistance.from_clearance(grid.values, grid.xs, grid.ys, cfg.robot_radius + margin)
            self._fields[margin] = geodesic, geodesic.field(self._episode.goal, cfg.goal_radius)
        return self._fields[margin]

    def act(self) -> int:
        """The teacher's action in the env's current state."""
        core, cfg = self.nav.core, self.nav.config
        if core.episode is not self._episode:
            self._episode, self._fields = core.episode, {}
            self._seen.reset()
        if self._seen.look(core):
            self._fields = {}
        grid = self._seen.clearance_map(core)
        x, y, yaw = core.pose
        most = math.ceil(180 / cfg.turn_deg)
        turns = np.array(sorted(range(-most, most + 1), key=abs))  # the current heading first: ties go to the fewest
        headings = yaw + turns * math.radians(cfg.turn_deg)
        start = np.array([x, y])
        ends = start + cfg.forward_step * np.stack([np.cos(headings), np.sin(headings)], axis=1)
        swept = start + np.linspace(0.0, 1.0, 6)[None, :, None] * (ends - start)[:, None, :]  # (turns, 6, 2)
        free = grid.clearance_at_points(swept).reshape(len(turns), -1).min(axis=1) >= cfg.robot_radius
        for margin in (self.margin, 0.0):
            geodesic, field = self._field(grid, margin)
            distance = np.where(free, geodesic.at_points(field, ends), np.inf)
            if np.isfinite(distance).any():
                if distance[0] <= distance.min() + self.forward_tolerance:  # turns[0] is the current heading
                    return FORWARD
                return TURN_LEFT if turns[int(np.argmin(distance))] > 0 else TURN_RIGHT
        return TURN_LEFT  # boxed in on the known map: turning is the only move that cannot collide

    def __call__(self, tensordict: TensorDictBase) -> TensorDictBase:
        tensordict.set("action", torch.tensor(self.act()))
        return tensordict


def baseline_policy(name: str, env: EnvBase):
    """The scripted row ``name`` (``BASELINES``) for ``env``, turning within half a turn step."""
    tolerance = base_env(env).config.turn_deg / 2
    if name == "follower":
        return SubgoalFollower(tolerance)
    if name == "oracle":
        return OracleFollower(env, tolerance)
    if name == "replanner":
        return Replanner(env, tolerance)
    if name == "geodesic":
        return GeodesicTeacher(env)
    if name == "occupancy":
        return OccupancyReplanner(env, tolerance)
    raise ValueError(f"unknown baseline {name!r}; choose one of {list(BASELINES)}")


def follow_episode(env, seed: int) -> TensorDictBase:
    """Drive the follower (tolerance: half the turn angle) through the episode seeded ``seed``."""
    return rollout_episode(env, baseline_policy("follower", env), seed)
