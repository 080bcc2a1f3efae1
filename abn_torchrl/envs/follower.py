"""A scripted sub-goal follower: turn toward the current sub-goal, then go forward."""

from __future__ import annotations

import math

import torch
from tensordict import TensorDictBase

from abn_torchrl.envs.home_nav import FORWARD, TURN_LEFT, TURN_RIGHT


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


def follow_episode(env, seed: int, tolerance_deg: float | None = None) -> TensorDictBase:
    """Reset ``env`` with ``seed`` and drive the follower until the episode ends; returns the rollout."""
    env.set_seed(seed)
    policy = SubgoalFollower(env.config.turn_deg / 2 if tolerance_deg is None else tolerance_deg)
    return env.rollout(env.config.max_steps, policy, break_when_any_done=True)
