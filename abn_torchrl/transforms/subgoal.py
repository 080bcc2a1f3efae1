"""Sub-goal (angle, distance) to the network's normalised vector input."""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform


class SubgoalEncoding(Transform):
    """``subgoal`` (angle rad, distance m) -> (angle / pi, min(distance, max_distance) / max_distance),
    both in [-1, 1] and [0, 1], so the 1x1-conv + sigmoid sub-goal maps start in their useful range.
    The vectors under ``append_keys`` (e.g. the previous actions' one-hots of :class:`PreviousAction`, or
    the env's ``obstacle_scan``) are appended in that order.

    Args:
        max_distance: distance (m) mapped to 1; farther sub-goals are clipped.
        in_key: the raw sub-goal.
        out_key: the encoding written.
        append_keys: the vectors appended, in order.
    """

    def __init__(
        self,
        max_distance: float = 2.0,
        in_key: str = "subgoal",
        out_key: str = "subgoal_features",
        append_keys: Sequence[str] = (),
    ) -> None:
        if not max_distance > 0:
            raise ValueError(f"max_distance must be positive, got {max_distance}")
        super().__init__(in_keys=[in_key], out_keys=[out_key])
        self.max_distance = max_distance
        self.append_keys = tuple(append_keys)

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        subgoal = next_tensordict.get(self.in_keys[0])
        angle = subgoal[..., 0] / math.pi
        distance = subgoal[..., 1].clamp(0.0, self.max_distance) / self.max_distance
        features = torch.stack([angle, distance], dim=-1)
        if self.append_keys:
            features = torch.cat([features, *(next_tensordict.get(key) for key in self.append_keys)], dim=-1)
        next_tensordict.set(self.out_keys[0], features)
        return next_tensordict

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        in_spec = observation_spec[self.in_keys[0]]
        low = torch.tensor([-1.0, 0.0]).expand(in_spec.shape)
        high = torch.ones(in_spec.shape)
        for key in self.append_keys:
            extra = observation_spec[key]
            low, high = torch.cat([low, extra.space.low], -1), torch.cat([high, extra.space.high], -1)
        observation_spec[self.out_keys[0]] = Bounded(
            low, high, shape=low.shape, dtype=torch.float32, device=in_spec.device
        )
        return observation_spec
