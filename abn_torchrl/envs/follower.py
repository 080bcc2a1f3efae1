"""Scripted drivers without a camera: the sub-goal follower (blind; the paper's map alone) and the
oracle (privileged: it plans on the true map, clutter included)."""

from __future__ import annotations

import math

import numpy as np
import torch
from tensordict import TensorDictBase
from torchrl.envs import EnvBase

from abn_torchrl.envs.core import FORWARD, TURN_LEFT, TURN_RIGHT
from abn_torchrl.envs.episodes import Episode
from abn_torchrl.envs.evaluation import base_env, rollout_episode
from abn_torchrl.planning import PathNotFound, plan_path

BASELINES = ("follower", "oracle")  # the camera-less rows of Table I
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


def true_map_path(episode: Episode, robot_radius: float, seed: int = 0) -> np.ndarray | None:
    """An RRT* path from the episode's start to its goal on the true map (clutter included), with
    the widest clearance of ``ORACLE_MARGINS_M`` that has one; None if none has."""
    world = episode.world
    cmap = world.clearance_map
    for margin in ORACLE_MARGINS_M:
        inflation = robot_radius + margin
        try:
            return plan_path(lambda x, y, r=inflation: cmap.clearance_at(x, y) >= r, world.layout.bounds,
                             episode.start[:2], episode.goal, seed=seed)  # fmt: skip
        except (PathNotFound, ValueError):
            continue
    return None


class OracleFollower:
    """A privileged upper bound: at each episode's first step it plans on the true map (what a robot
    that knew the clutter would drive, :func:`true_map_path`), then follows that path's points
    (turn toward the first one farther than ``reach_m``, then forward). Without a path it falls
    back to the sub-goal follower. Reads ``"pose"``; one env, unbatched."""

    def __init__(self, env: EnvBase, tolerance_deg: float, reach_m: float = 0.2) -> None:
        self.nav = base_env(env)
        self.tolerance = math.radians(tolerance_deg)
        self.reach = reach_m
        self._fallback = SubgoalFollower(tolerance_deg)
        self._episode: Episode | None = None
        self._waypoints: np.ndarray | None = None
        self._target = 1

    def __call__(self, tensordict: TensorDictBase) -> TensorDictBase:
        episode = self.nav.episode
        if episode is not self._episode:
            self._episode, self._target = episode, 1
            self._waypoints = true_map_path(episode, self.nav.config.robot_radius)
        if self._waypoints is None:
            return self._fallback(tensordict)
        x, y, yaw = tensordict.get("pose").tolist()
        while self._target < len(self._waypoints) - 1 and math.dist((x, y), self._waypoints[self._target]) < self.reach:
            self._target += 1
        tx, ty = self._waypoints[self._target]
        angle = math.remainder(math.atan2(ty - y, tx - x) - yaw, 2 * math.pi)
        tensordict.set("action", _steer(torch.tensor(angle), self.tolerance))
        return tensordict


def baseline_policy(name: str, env: EnvBase):
    """The camera-less row ``name`` (``BASELINES``) for ``env``, turning within half a turn step."""
    tolerance = base_env(env).config.turn_deg / 2
    if name == "follower":
        return SubgoalFollower(tolerance)
    if name == "oracle":
        return OracleFollower(env, tolerance)
    raise ValueError(f"unknown baseline {name!r}; choose one of {list(BASELINES)}")


def follow_episode(env, seed: int) -> TensorDictBase:
    """Drive the follower (tolerance: half the turn angle) through the episode seeded ``seed``."""
    return rollout_episode(env, baseline_policy("follower", env), seed)
