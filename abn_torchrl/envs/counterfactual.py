"""Counterfactual renders: the same pose without (some of) the clutter, and how much an agent's
greedy action depends on it (camera reliance)."""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np
import torch
from tensordict import TensorDictBase
from torchrl.envs import Compose, EnvBase, InitTracker, TensorDictPrimer, TransformedEnv

from abn_torchrl.envs.core import HomeNavCore
from abn_torchrl.envs.evaluation import base_env

# a recurrent actor's transforms (``is_init``, ``recurrent_state``): the counterfactual keeps the real step's
STATE_CARRIERS = (InitTracker, TensorDictPrimer)


def clutter_masks(core: HomeNavCore, max_distance_m: float) -> list[np.ndarray]:
    """Per clutter item (``episode.world.layout.clutter`` order), its pixels (H, W) in the current
    view that are nearer than ``max_distance_m``."""
    ids, depth = core.renderer.entity_view(core.pose)
    near = depth < max_distance_m
    return [(ids == entity) & near for entity in core.renderer.clutter_entity_ids]


def render_without_clutter(core: HomeNavCore, indices: Iterable[int] | None = None) -> dict[str, np.ndarray]:
    """The core's sensors at the current pose with the clutter items ``indices`` (all by default)
    gone. Sensor noise comes from a fixed seed, never from the episode's own noise stream, so
    asking a counterfactual does not change the episode."""
    with core.renderer.clutter_hidden(indices):
        return core.renderer.render(core.pose, core.config.sensors, np.random.default_rng(0))


def counterfactual_observation(
    env: EnvBase, tensordict: TensorDictBase, indices: Iterable[int] | None = None
) -> TensorDictBase:
    """The observation ``tensordict`` (of ``env``'s current state) re-rendered without the clutter
    items ``indices`` (all by default), through ``env``'s own transforms (but :data:`STATE_CARRIERS`)."""
    counterfactual = tensordict.exclude("action").clone()
    for key, value in render_without_clutter(base_env(env).core, indices).items():
        counterfactual.set(key, torch.from_numpy(value))
    if not isinstance(env, TransformedEnv):
        return counterfactual
    transforms = env.transform.transforms if isinstance(env.transform, Compose) else [env.transform]
    for transform in transforms:
        if not isinstance(transform, STATE_CARRIERS):
            counterfactual = transform(counterfactual)
    return counterfactual


class CameraReliance:
    """Wraps a greedy policy; on every state with clutter in view nearer than ``max_distance_m``
    (at least ``min_pixels`` of it), also asks the policy about the same pose rendered without the
    clutter and records whether the action changes. The counterfactual goes through the env's own
    transforms, so it stays in the input distribution (unlike a zeroed image).

    ``records`` holds one bool per such state; :attr:`reliance` is their mean.
    """

    def __init__(
        self,
        policy: Callable[[TensorDictBase], TensorDictBase],
        env: EnvBase,
        max_distance_m: float = 1.5,
        min_pixels: int = 8,
    ) -> None:
        self.policy = policy
        self.env = env
        self.max_distance = max_distance_m
        self.min_pixels = min_pixels
        self.records: list[bool] = []

    def __call__(self, tensordict: TensorDictBase) -> TensorDictBase:
        tensordict = self.policy(tensordict)
        core = base_env(self.env).core
        if sum(int(mask.sum()) for mask in clutter_masks(core, self.max_distance)) >= self.min_pixels:
            action = self.policy(counterfactual_observation(self.env, tensordict))["action"]
            self.records.append(bool((action != tensordict["action"]).any()))
        return tensordict

    @property
    def reliance(self) -> float:
        return float(np.mean(self.records)) if self.records else float("nan")
