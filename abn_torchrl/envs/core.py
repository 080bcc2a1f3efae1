"""HomeNavCore: the simulator behind both env interfaces (TorchRL and Gymnasium), and its options."""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from abn_torchrl.envs.clutter import ClutterConfig, ClutterPlacer
from abn_torchrl.envs.episodes import Episode, EpisodeError, EpisodeSampler, World
from abn_torchrl.envs.geodesic import GeodesicDistance
from abn_torchrl.envs.obstacle_memory import ObstacleMemory
from abn_torchrl.envs.progress import PathProgress
from abn_torchrl.planning import PlannerConfig
from abn_torchrl.scene.appearance import get_appearance
from abn_torchrl.scene.geometry import Footprints
from abn_torchrl.scene.homes import load_homes
from abn_torchrl.scene.layout import Furniture, Layout, items_footprints
from abn_torchrl.scene.renderer import SENSORS, CameraConfig, HomeRenderer

FORWARD, TURN_LEFT, TURN_RIGHT = 0, 1, 2
ACTION_NAMES = ("forward", "turn_left", "turn_right")
PROGRESS_MEASURES = ("euclidean", "geodesic")
HOME_DRAWS = 10  # homes drawn per reset before the sampler's error stands (a rare RRT* miss in a pool home)
FAILED_KEPT = 256  # failed episodes an env keeps for ``replay_failed`` (the oldest are dropped beyond)
REPLAY_STREAM = 0x5EED  # with the episode seed, seeds the coin of ``replay_failed`` apart from the episode stream
WALKER_GAP_M = 0.05  # a walker waits while its next position would come nearer the robot's disc than this (plus
# the collision margin: a walker must not leave the robot where every forward step crashes)


@dataclass(frozen=True)
class Rewards:
    """Reward terms. ``r_dist = dist_scale * (d_before - d_after)`` on forward steps, where d is the
    distance to the current sub-goal: Euclidean (``progress="euclidean"``, the paper's), or the
    shortest way round the obstacles of the true map, clutter included (``"geodesic"``, which the
    agent never sees: it only shapes the reward); ``step`` is added on every step, and ``proximity`` x
    ``max(0, 1 - gap / proximity_m)`` on every step that ends with a gap of less than ``proximity_m`` between the
    robot and the true map's nearest obstacle, clutter included (0: off)."""

    goal: float = 30.0
    crash: float = -5.0
    dist_scale: float = 4.0
    step: float = 0.0
    progress: str = "euclidean"
    proximity: float = 0.0
    proximity_m: float = 0.15

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name != "progress" and not _is_number(getattr(self, f.name)):
                raise ValueError(f"rewards.{f.name} must be a number, got {getattr(self, f.name)!r}")
        if self.progress not in PROGRESS_MEASURES:
            raise ValueError(f"rewards.progress must be one of {list(PROGRESS_MEASURES)}, got {self.progress!r}")
        if self.proximity_m <= 0:
            raise ValueError(f"rewards.proximity_m must be > 0 (metres of gap), got {self.proximity_m}")


@dataclass(frozen=True)
class HomeNavConfig:
    """Every option of the env; see ``docs/env.md`` for the reasoning behind the defaults.

    ``plan_on_nominal_layout``: with a randomised layout (``jitter_m``, ``jitter_deg``, ``swap_prob``),
    draw start, goal and RRT* path on the layout file's nominal furniture, as a robot planning on its
    map would, while collisions and rendering use the shifted furniture; the start is also free there.

    ``clutter``: the unmapped obstacles added to each episode after planning (:class:`ClutterConfig`).
    ``collision_margin``: a forward step whose sweep comes nearer an obstacle than ``robot_radius`` plus this
    crashes (a training option: the evaluation app sets it to 0 for every agent, so a crash then teaches a
    margin that the held-out trials do not charge); at most ``planning_margin``.
    ``subgoal_track_radius``: if positive, a sub-goal also counts as passed once the robot, within this
    distance of the path, has driven past it along the path (``PathProgress``); 0 (the default) turns
    that off: sub-goals are passed within ``subgoal_radius`` plus their reach (docs/env.md).
    ``subgoal_lookahead``: if positive, the output also holds ``subgoal_ahead``, the (angle, distance) of
    this many sub-goals after the current one (the goal repeated past the path's end): where the path
    resumes beyond an obstacle on it; 0 (the default) shows the current sub-goal only, as the paper does.
    ``obstacle_memory``: if positive, the output also holds ``obstacle_scan``, this many bearing bins of
    what the camera's earlier views of the episode hit within ``obstacle_memory_range`` m
    (:class:`~abn_torchrl.envs.obstacle_memory.ObstacleMemory`); 0 (the default) turns it off.
    ``obstacle_memory_map``: the memory starts each episode with the planner's map (walls and mapped
    furniture), so the camera adds only what the map lacks; a blind agent's memory is the map alone.
    ``replay_failed``: with this probability a reset replays, instead of drawing the next episode, the
    oldest episode this env failed (crash, time-out or an outside truncation) and has not replayed since:
    Prioritized Level Replay (Jiang et al. 2021) with failure as the score. A training option (the
    evaluation app and every trained agent's deployed env set it to 0); 0, the default, leaves the stream alone.
    """

    layout: tuple[str, ...] = ("living_room",)
    sensors: tuple[str, ...] = ("semantic",)
    image_size: int = 64
    appearance: str = "sim"
    max_steps: int = 500
    robot_radius: float = 0.22
    collision_margin: float = 0.0
    robot_height: float = 1.0
    forward_step: float = 0.25
    turn_deg: float = 22.5
    camera_height: float = 0.9
    camera_pitch_deg: float = 25.0
    camera_fov_deg: float = 60.0
    subgoal_radius: float = 0.2
    goal_radius: float = 0.5
    planning_margin: float = 0.18
    min_goal_distance: float = 2.5
    subgoal_spacing: float = 1.0
    planner_iterations: int = 5000
    planner_min_iterations: int = 400
    planner_time_limit: float = 2.0
    rewards: Rewards = field(default_factory=Rewards)
    jitter_m: float = 0.0
    jitter_deg: float = 0.0
    swap_prob: float = 0.0
    plan_on_nominal_layout: bool = False
    clutter: ClutterConfig = field(default_factory=ClutterConfig)
    subgoal_track_radius: float = 0.0
    subgoal_lookahead: int = 0
    obstacle_memory: int = 0
    obstacle_memory_range: float = 2.0
    obstacle_memory_map: bool = False
    replay_failed: float = 0.0

    def __post_init__(self) -> None:
        layouts = (self.layout,) if isinstance(self.layout, str) else tuple(self.layout)
        object.__setattr__(self, "layout", layouts)
        object.__setattr__(self, "sensors", (self.sensors,) if isinstance(self.sensors, str) else tuple(self.sensors))
        object.__setattr__(self, "rewards", _nested(self.rewards, Rewards, "rewards"))
        object.__setattr__(self, "clutter", _nested(self.clutter, ClutterConfig, "clutter"))
        if not layouts:
            raise ValueError("layout: give at least one layout name")
        unknown = [s for s in self.sensors if s not in SENSORS]
        if unknown:
            raise ValueError(f"sensors: unknown {unknown}; choose from {list(SENSORS)} (none for a blind agent)")
        if not isinstance(self.image_size, int) or self.image_size <= 0:
            raise ValueError(f"image_size must be a positive integer, got {self.image_size!r}")
        try:
            get_appearance(self.appearance)
        except ValueError as err:
            raise ValueError(f"appearance: {err}") from None
        positive = (
            "max_steps robot_radius robot_height forward_step turn_deg subgoal_radius goal_radius "
            "subgoal_spacing planner_iterations planner_min_iterations planner_time_limit camera_height"
        )
        for name in positive.split():
            if not (_is_number(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        for name in (
            "planning_margin",
            "collision_margin",
            "min_goal_distance",
            "jitter_m",
            "jitter_deg",
            "subgoal_track_radius",
        ):
            if not (_is_number(getattr(self, name)) and getattr(self, name) >= 0):
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)!r}")
        if self.collision_margin > self.planning_margin:
            raise ValueError(f"collision_margin must be at most planning_margin ({self.planning_margin}): the planned "
                             f"path keeps only that much room, got {self.collision_margin!r}")  # fmt: skip
        for name in ("camera_pitch_deg", "camera_fov_deg"):
            if not _is_number(getattr(self, name)):
                raise ValueError(f"{name} must be a number, got {getattr(self, name)!r}")
        if not (_is_number(self.swap_prob) and 0 <= self.swap_prob <= 1):
            raise ValueError(f"swap_prob must be in [0, 1], got {self.swap_prob}")
        if not (_is_number(self.replay_failed) and 0 <= self.replay_failed < 1):
            raise ValueError(f"replay_failed must be a probability in [0, 1) (0: off), got {self.replay_failed!r}")
        ahead = self.subgoal_lookahead
        if isinstance(ahead, bool) or not isinstance(ahead, int) or ahead < 0:
            raise ValueError(f"subgoal_lookahead must be a number of sub-goals >= 0 (0: off), got {ahead!r}")
        bins = self.obstacle_memory
        if isinstance(bins, bool) or not isinstance(bins, int) or bins < 0:
            raise ValueError(f"obstacle_memory must be a number of bearing bins >= 0 (0: off), got {bins!r}")
        if not isinstance(self.obstacle_memory_map, bool):
            raise ValueError(f"obstacle_memory_map must be true or false, got {self.obstacle_memory_map!r}")
        if self.obstacle_memory_map and not bins:
            raise ValueError("obstacle_memory_map: the map goes into the obstacle memory: set obstacle_memory > 0")
        if bins and not (self.sensors or self.obstacle_memory_map):
            raise ValueError("obstacle_memory: the memory holds what the camera saw, so it needs a camera (not blind) "
                             "or the map (obstacle_memory_map=true)")  # fmt: skip
        if not (_is_number(self.obstacle_memory_range) and self.obstacle_memory_range > 0):
            raise ValueError(f"obstacle_memory_range must be positive, got {self.obstacle_memory_range!r}")
        if not isinstance(self.plan_on_nominal_layout, bool):
            raise ValueError(f"plan_on_nominal_layout must be true or false, got {self.plan_on_nominal_layout!r}")

    @classmethod
    def from_options(cls, owner: str, **options) -> HomeNavConfig:
        """The config from keyword options; an unknown option is a ``TypeError`` naming ``owner``, worded
        as Python's own (wrappers such as torchrl's ``GymEnv`` retry without a kwarg named in it)."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(options) - known)
        if unknown:
            raise TypeError(
                f"{owner}() got an unexpected keyword argument {unknown[0]!r} "
                f"(unknown options {unknown}; known options: {sorted(known)})"
            )
        return cls(**options)

    @property
    def camera(self) -> CameraConfig:
        return CameraConfig(
            image_size=self.image_size,
            height=self.camera_height,
            pitch_deg=self.camera_pitch_deg,
            fov_deg=self.camera_fov_deg,
        )

    @property
    def planner(self) -> PlannerConfig:
        return PlannerConfig(
            iterations=self.planner_iterations,
            min_iterations=min(self.planner_min_iterations, self.planner_iterations),
            check_resolution_m=0.03,
            time_limit_s=self.planner_time_limit,
            subgoal_spacing_m=self.subgoal_spacing,
        )


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _nested(value: object, cls: type, key: str) -> object:
    """A nested options dataclass (``cls``) from a mapping such as a config node; an unknown key is
    an error naming ``key``."""
    if not isinstance(value, Mapping):
        return value
    unknown = sorted(set(value) - {f.name for f in dataclasses.fields(cls)})
    if unknown:
        raise ValueError(f"{key}: unknown keys {unknown}")
    return cls(**dict(value))


def _wrap_angle(angle: float) -> float:
    """Wrap to (-pi, pi]."""
    wrapped = math.remainder(angle, 2 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


class HomeNavCore:
    """The navigation task itself: episodes, robot kinematics, collisions, rewards, sub-goals and
    the rendered observation, as numpy arrays. ``HomeNavEnv`` and ``HomeNavGymEnv`` adapt it.

    :meth:`reset` and :meth:`step` return fresh arrays keyed like the TorchRL env's output: the
    requested sensors, ``obstacle_scan`` (bins,) with ``obstacle_memory``, ``subgoal`` (2,),
    ``subgoal_ahead`` (2 * K,) with ``subgoal_lookahead`` K, ``pose`` (3,),
    ``goal_distance`` (1,) and ``reward`` (1,) float32, and ``collision``,
    ``success``, ``terminated``, ``truncated``, ``done`` bool (1,).

    Args:
        config: the options.
        seed: seed of the episode stream (:meth:`seed` reseeds it).
    """

    def __init__(self, config: HomeNavConfig, seed: int | None = None) -> None:
        self.config = cfg = config
        self.homes: list[list[Layout]] = [load_homes(name) for name in cfg.layout]
        self.layouts: list[Layout] = [layout for homes in self.homes for layout in homes]
        self._check_fixed_endpoints()
        self._worlds = {id(layout): World(layout, cfg.robot_height) for layout in self.layouts}
        clutter = (ClutterPlacer(cfg.clutter, cfg.robot_radius, cfg.robot_height, cfg.collision_margin)
                   if cfg.clutter.enabled else None)  # fmt: skip
        self.sampler = EpisodeSampler(
            cfg.robot_radius, cfg.planning_margin, cfg.min_goal_distance, cfg.planner, clutter
        )
        self.renderer = HomeRenderer(cfg.camera, get_appearance(cfg.appearance))
        self.memory = (
            ObstacleMemory(cfg.obstacle_memory, cfg.obstacle_memory_range, max_height=cfg.robot_height)
            if cfg.obstacle_memory else None
        )  # fmt: skip
        self.episode: Episode | None = None
        self._world = self._worlds[id(self.layouts[0])]
        self._walked = np.zeros(0)  # metres each of ``episode.walkers`` has walked
        self._walked_trace: list[np.ndarray] = []  # ``_walked`` at the episode's start and after every step
        self._walker_footprints: Footprints | None = None
        self._pose = np.zeros(3)
        self.progress: PathProgress | None = None
        self._geodesic: GeodesicDistance | None = None
        self._geodesic_fields: dict[int, np.ndarray] = {}
        self.collided_with_clutter = False
        self.succeeded = False
        self.replaying = False
        self._steps = 0
        self.seed(seed)

    def _check_fixed_endpoints(self) -> None:
        """A layout's fixed start or goal must leave room for the robot and the planning margin."""
        needed = self.config.robot_radius + self.config.planning_margin
        for layout in self.layouts:
            footprints = layout.footprints(self.config.robot_height)
            for key in ("start", "goal"):
                point = getattr(layout, key)
                if point is None:
                    continue
                clearance = float(footprints.clearance(np.asarray(point[:2]))[0])
                if clearance < needed:
                    raise ValueError(
                        f"layout {layout.name!r} ({layout.source}): {key} {tuple(point[:2])} is {clearance:.2f} m from "
                        f"an obstacle; the robot needs {needed:.2f} m (robot_radius + planning_margin)"
                    )

    def seed(self, seed: int | None) -> None:
        """Restart the episode stream: the resets after ``seed(s)`` are the same for the same ``s``."""
        self._rng = np.random.default_rng(seed)
        self._noise_rng = np.random.default_rng(self._rng.integers(2**63))
        self._replay_rng = np.random.default_rng(None if seed is None else [seed, REPLAY_STREAM])
        self._failed: deque[dict] = deque(maxlen=FAILED_KEPT)  # episode streams' states at failed episodes' draws
        self._episode_state: dict | None = None

    def is_free(self, x: float, y: float) -> bool:
        """Whether the robot footprint centred at (x, y) touches no furniture, clutter (walkers where they are
        now) or wall."""
        return bool(self.clearance(np.array([x, y]))[0] >= self.config.robot_radius)

    def clearance(self, points: np.ndarray) -> np.ndarray:
        """Distance from each point to the nearest obstacle of the true map now: walls, furniture, clutter, and
        the walkers where they are."""
        return self._with_walkers(self._world.clearance(points), points)

    def _clutter_clearance(self, points: np.ndarray) -> np.ndarray:
        return self._with_walkers(self._world.clutter_clearance(points), points)

    def _with_walkers(self, clearance: np.ndarray, points: np.ndarray) -> np.ndarray:
        walkers = self._walker_footprints
        return clearance if walkers is None else np.minimum(clearance, walkers.clearance(points))

    def _move_walkers(self) -> None:
        """Each walker takes its next step unless it would then come within ``WALKER_GAP_M`` (plus the collision
        margin) of the robot's disc (it waits); the renderer shows them where they are."""
        cfg, fixed = self.config, len(self._world.layout.clutter)
        keep = WALKER_GAP_M + cfg.collision_margin
        for i, walker in enumerate(self.episode.walkers):
            person = walker.at(self._walked[i] + walker.speed_m)
            gap = items_footprints((person,), cfg.robot_height).clearance(self._pose[None, :2])[0] - cfg.robot_radius
            if gap < keep:
                continue
            self._walked[i] += walker.speed_m
            self.renderer.move_clutter(fixed + i, person)
        self._walked_trace.append(self._walked.copy())
        self._walker_footprints = items_footprints(self.walkers, cfg.robot_height)

    def _new_worlds(self, rng: np.random.Generator) -> tuple[World, World]:
        """The next episode's world and the world its start, goal and path are planned on."""
        cfg = self.config
        homes = self.homes[int(rng.integers(len(self.homes)))]
        layout = homes[int(rng.integers(len(homes)))] if len(homes) > 1 else homes[0]
        nominal = self._worlds[id(layout)]
        if not (cfg.jitter_m or cfg.jitter_deg or cfg.swap_prob):
            return nominal, nominal
        shifted = layout.randomized(rng, cfg.jitter_m, math.radians(cfg.jitter_deg), cfg.swap_prob)
        world = World(shifted, cfg.robot_height)
        return world, nominal if cfg.plan_on_nominal_layout else world

    def _episode_stream(self) -> np.random.Generator:
        """The generator the next episode is drawn from: the stream's, or with ``replay_failed`` one set back
        to where a failed episode was drawn (each failure is replayed once; failing again queues it again)."""
        if not self.config.replay_failed:
            return self._rng
        if self._episode_state is not None and not self.succeeded:  # the last episode drawn since seed()
            self._failed.append(self._episode_state)
        self.replaying = bool(self._failed) and self._replay_rng.random() < self.config.replay_failed
        rng = self._rng
        if self.replaying:
            rng = np.random.default_rng()
            rng.bit_generator.state = self._failed.popleft()
        self._episode_state = rng.bit_generator.state
        return rng

    def reset(self) -> dict[str, np.ndarray]:
        """Draw the next episode from the stream (or replay a failed one, ``replay_failed``) and return its
        first observation."""
        rng = self._episode_stream()
        for draw in range(HOME_DRAWS):  # with several homes, one that yields no episode is passed over
            world, plan_world = self._new_worlds(rng)
            try:
                self.episode = self.sampler.sample(world, rng, plan_world)
                break
            except EpisodeError:
                if len(self.layouts) == 1 or draw == HOME_DRAWS - 1:
                    raise
        cfg = self.config
        self.renderer.load(self.episode.world.layout)
        self._world = self.episode.fixed_world  # the walkers' footprints move apart from it
        self._walked = np.zeros(len(self.episode.walkers))
        self._walked_trace = [self._walked.copy()]
        self._walker_footprints = items_footprints(self.walkers, cfg.robot_height) if self.episode.walkers else None
        self._pose = np.array(self.episode.start, dtype=np.float64)
        self.progress = PathProgress(
            self.episode.path, self.episode.subgoals, cfg.subgoal_radius, cfg.subgoal_track_radius,
            window_m=2 * cfg.subgoal_spacing, reach=self.episode.subgoal_reach,
        )  # fmt: skip
        self._geodesic, self._geodesic_fields = None, {}
        if cfg.rewards.progress == "geodesic":  # the home's clearance grid (once per home) plus the standing clutter
            home = world.clearance_map
            clutter = self._world.layout.clutter
            values = self.sampler.clutter.true_clearance(home, clutter) if clutter else home.values
            self._geodesic = GeodesicDistance.from_clearance(values, home.xs, home.ys, cfg.robot_radius)
        if self.memory is not None:
            self.memory.reset(self._world.layout.size)
            if cfg.obstacle_memory_map:
                self.memory.add_map(self.episode.map.clearance)
        self.collided_with_clutter = False
        self.succeeded = False
        self._steps = 0
        return self._output(collision=False, success=False)

    def step(self, action: int) -> dict[str, np.ndarray]:
        """Apply ``action`` (0 forward, 1 turn left, 2 turn right) and return the step's output."""
        if self.episode is None:
            raise RuntimeError("call reset() before step()")
        if action not in (FORWARD, TURN_LEFT, TURN_RIGHT):
            raise ValueError(f"action must be 0 (forward), 1 (turn left) or 2 (turn right), got {action}")
        cfg = self.config
        reward, collision = cfg.rewards.step, False
        if action == FORWARD:
            x, y, yaw = self._pose
            before = self._subgoal_distance()
            target = np.array([x + cfg.forward_step * math.cos(yaw), y + cfg.forward_step * math.sin(yaw)])
            n_checks = max(2, math.ceil(cfg.forward_step / 0.05) + 1)
            swept = np.linspace(self._pose[:2], target, n_checks)
            hit_within = cfg.robot_radius + cfg.collision_margin
            if (self.clearance(swept) < hit_within).any():
                collision = True
                self.collided_with_clutter = bool((self._clutter_clearance(swept) < hit_within).any())
                reward += cfg.rewards.crash
            else:
                self._pose[:2] = target
                progress = before - self._subgoal_distance()
                reward += cfg.rewards.dist_scale * progress if math.isfinite(progress) else 0.0
        else:
            turn = math.radians(cfg.turn_deg) * (1 if action == TURN_LEFT else -1)
            self._pose[2] = _wrap_angle(self._pose[2] + turn)
        success = False
        if not collision:
            if cfg.rewards.proximity:
                gap = float(self.clearance(self._pose[None, :2])[0]) - cfg.robot_radius
                reward += cfg.rewards.proximity * max(0.0, 1.0 - gap / cfg.rewards.proximity_m)
            success = math.dist(self._pose[:2], self.episode.goal) < cfg.goal_radius
            reward += cfg.rewards.goal * self.progress.update(self._pose[:2])
            if success:
                self.progress.index = len(self.episode.subgoals) - 1
                reward += cfg.rewards.goal
                self.succeeded = True
        if self.episode.walkers:
            self._move_walkers()
        self._steps += 1
        terminated = collision or success
        truncated = not terminated and self._steps >= cfg.max_steps
        return self._output(collision, success, reward, terminated, truncated)

    @property
    def geodesic(self) -> GeodesicDistance | None:
        """The episode's geodesic grid on the true map (``rewards.progress="geodesic"``), else None."""
        return self._geodesic

    @property
    def subgoal_index(self) -> int:
        """Index of the current sub-goal in ``episode.subgoals``."""
        return self.progress.index

    def _subgoal_distance(self) -> float:
        """The distance that ``rewards.progress`` measures to the current sub-goal."""
        if self._geodesic is None:
            return math.dist(self._pose[:2], self.progress.subgoal)
        index = self.progress.index
        if index not in self._geodesic_fields:  # one Dijkstra per sub-goal, when it becomes current
            self._geodesic_fields[index] = self._geodesic.field(self.progress.subgoal, self.progress.radii[index])
        return self._geodesic.at(self._geodesic_fields[index], self._pose[:2])

    def subgoal(self, ahead: int = 0) -> tuple[float, float]:
        """The current sub-goal (or the one ``ahead`` after it, the goal past the path's end) as (angle relative
        to the heading, positive left; distance)."""
        subgoals = self.progress.subgoals
        sx, sy = subgoals[min(self.progress.index + ahead, len(subgoals) - 1)]
        x, y, yaw = self._pose
        return _wrap_angle(math.atan2(sy - y, sx - x) - yaw), math.hypot(sx - x, sy - y)

    @property
    def walkers(self) -> tuple[Furniture, ...]:
        """The walkers (``episode.walkers``) where they are now."""
        return self._walkers_after(self._walked)

    def _walkers_after(self, walked: np.ndarray) -> tuple[Furniture, ...]:
        walkers = self.episode.walkers if self.episode is not None else ()
        return tuple(walker.at(metres) for walker, metres in zip(walkers, walked, strict=True))

    def _home_with(self, walkers: tuple[Furniture, ...]) -> Layout:
        layout = self._world.layout
        return dataclasses.replace(layout, clutter=layout.clutter + walkers) if walkers else layout

    @property
    def layout_now(self) -> Layout:
        """The episode's home as it stands now: ``episode.world``'s layout with the walkers where they are."""
        return self._home_with(self.walkers)

    def layouts_so_far(self) -> list[Layout]:
        """The home as each step of the episode found it and as the last one left it (``steps + 1`` layouts,
        aligned with the poses of ``trajectory_poses``): ``layout_now`` with the walkers where they were then."""
        if self.episode is None or not self.episode.walkers:
            return [self._world.layout] * (self._steps + 1)
        return [self._home_with(self._walkers_after(walked)) for walked in self._walked_trace]

    @property
    def pose(self) -> tuple[float, float, float]:
        return tuple(float(v) for v in self._pose)

    def _output(
        self, collision: bool, success: bool, reward: float = 0.0, terminated: bool = False, truncated: bool = False
    ) -> dict[str, np.ndarray]:
        """The rendered sensors plus the scalars, which are views of two small arrays (one float32,
        one bool) to keep steps cheap."""
        out = self.renderer.render(tuple(self._pose), self.config.sensors, self._noise_rng)
        if self.memory is not None:  # the earlier views only: the current one is in the image
            out["obstacle_scan"] = self.memory.scan(tuple(self._pose))
            if self.config.sensors:  # a blind agent's memory holds the map alone
                self.memory.add(self.renderer.world_points())
        if self.config.subgoal_lookahead:
            ahead = range(1, self.config.subgoal_lookahead + 1)
            out["subgoal_ahead"] = np.array([v for k in ahead for v in self.subgoal(k)], dtype=np.float32)
        goal_distance = math.dist(self._pose[:2], self.episode.goal)
        values = np.array([*self.subgoal(), *self._pose, goal_distance, reward], dtype=np.float32)
        flags = np.array([collision, success, terminated, truncated, terminated or truncated])
        out.update(subgoal=values[0:2], pose=values[2:5], goal_distance=values[5:6], reward=values[6:7])
        out.update(collision=flags[0:1], success=flags[1:2], terminated=flags[2:3], truncated=flags[3:4])
        out["done"] = flags[4:5]
        return out
