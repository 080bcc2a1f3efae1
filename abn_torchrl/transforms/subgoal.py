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
    The vectors of further (angle, distance) pairs under ``pair_keys`` (the env's ``subgoal_ahead``) are
    encoded the same way and follow it; then the vectors under ``append_keys`` (e.g. the previous actions'
    one-hots of :class:`PreviousAction`, or the env's ``obstacle_scan``) are appended in that order.

    Args:
        max_distance: distance (m) mapped to 1; farther sub-goals are clipped.
        in_key: the raw sub-goal.
        out_key: the encoding written.
        pair_keys: vectors of (angle, distance) pairs encoded like ``in_key``, in order.
        append_keys: the vectors appended, in order.
    """

    def __init__(
        self,
        max_distance: float = 2.0,
        in_key: str = "subgoal",
        out_key: str = "subgoal_features",
        pair_keys: Sequence[str] = (),
        append_keys: Sequence[str] = (),
    ) -> None:
        if not max_distance > 0:
            raise ValueError(f"max_distance must be positive, got {max_distance}")
        super().__init__(in_keys=[in_key, *pair_keys], out_keys=[out_key])
        self.max_distance = max_distance
        self.append_keys = tuple(append_keys)

    def _encode(self, pairs: torch.Tensor) -> torch.Tensor:
        pairs = pairs.unflatten(-1, (-1, 2))
        angle = pairs[..., 0] / math.pi
        distance = pairs[..., 1].clamp(0.0, self.max_distance) / self.max_distance
        return torch.stack([angle, distance], dim=-1).flatten(-2)

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        features = [self._encode(next_tensordict.get(key)) for key in self.in_keys]
        features += [next_tensordict.get(key) for key in self.append_keys]
        features = torch.cat(features, dim=-1)
        next_tensordict.set(self.out_keys[0], features)
        return next_tensordict

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        in_spec = observation_spec[self.in_keys[0]]
        low = torch.tensor([-1.0, 0.0]).repeat(sum(observation_spec[key].shape[-1] // 2 for key in self.in_keys))
        low = low.expand(*in_spec.shape[:-1], -1)
        high = torch.ones(low.shape)
        for key in self.append_keys:
            extra = observation_spec[key]
            low, high = torch.cat([low, extra.space.low], -1), torch.cat([high, extra.space.high], -1)
        observation_spec[self.out_keys[0]] = Bounded(
            low, high, shape=low.shape, dtype=torch.float32, device=in_spec.device
        )
        return observation_spec
