"""A scripted sub-goal follower: turn toward the current sub-goal, then go forward."""

from __future__ import annotations

import math

import torch
from tensordict import TensorDictBase

from abn_torchrl.envs.core import FORWARD, TURN_LEFT, TURN_RIGHT
from abn_torchrl.envs.evaluation import base_env, rollout_episode


class SubgoalFollower:
    """Policy over ``"subgoal"`` that writes ``"action"``: forward when the sub-goal lies within
    ``tolerance_deg`` of the heading, otherwise turn toward it. Works on single or batched tensordicts."""

    def __init__(self, tolerance_deg: float) -> None:
        self.tolerance = math.radians(tolerance_deg)

    def __call__(self, tensordict: TensorDictBase) -> TensorDictBase:
        angle = tensordict.get("subgoal")[..., 0]
        action = torch.full_like(angle, FORWARD, dtype=torch.int64)
        action[angle > self.tolerance] = TURN_LEFT
        action[angle < -self.tolerance] = TURN_RIGHT
        tensordict.set("action", action)
        return tensordict


def follow_episode(env, seed: int) -> TensorDictBase:
    """Drive the follower (tolerance: half the turn angle) through the episode seeded ``seed``."""
    return rollout_episode(env, SubgoalFollower(base_env(env).config.turn_deg / 2), seed)
