"""How long the robot has stayed in one place, as an observation: a greedy agent can see that it is stuck."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite, Unbounded
from torchrl.envs.transforms import Transform


class StallMeter(Transform):
    """Write ``out_key`` (1,): the steps since the robot was last more than ``radius`` m from where its
    current stay began, divided by ``window`` and capped at 1. A robot that drives reads about 0; one that
    turns in place or circles on the spot reads a value that grows by ``1 / window`` per step.

    The greedy DQNs' time-outs are such stays: the robot alternates left and right turns in front of an
    obstacle until the step limit (docs/dqn.md, "How the episodes end"). With the last actions as input
    that loop is a fixed point, since every pass through it shows the network the same input; this meter
    grows on every pass, so the input changes and the agent can learn to leave. The stay's start
    (``anchor_key``, x and y) travels in the tensordict, so the transform holds no state of its own.

    Args:
        window: the number of steps in one place that reads 1.
        radius: the distance (m) from the stay's start that ends the stay.
        pose_key: the env's pose (x, y, yaw).
        out_key: the meter written.
        anchor_key: the stay's start written.
    """

    def __init__(self, window: int, radius: float = 0.5, pose_key: str = "pose", out_key: str = "stall",
                 anchor_key: str = "stall_anchor") -> None:  # fmt: skip
        if isinstance(window, bool) or not isinstance(window, int) or window < 1:
            raise ValueError(f"window must be a number of steps >= 1, got {window!r}")
        if not radius > 0:
            raise ValueError(f"radius must be positive, got {radius!r}")
        super().__init__(in_keys=[pose_key], out_keys=[out_key, anchor_key])
        self.window, self.radius = window, radius

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict  # set by _step and _reset

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        return tensordict  # a re-transformed observation (e.g. a counterfactual render) keeps its own

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        out_key, anchor_key = self.out_keys
        position = next_tensordict.get(self.in_keys[0])[..., :2]
        anchor, meter = tensordict.get(anchor_key), tensordict.get(out_key)
        left = torch.linalg.vector_norm(position - anchor, dim=-1, keepdim=True) > self.radius
        steps = torch.round(meter * self.window) + 1  # exact while below the cap; saturated it stays there
        next_tensordict.set(out_key, torch.where(left, 0.0, torch.clamp(steps / self.window, max=1.0)))
        next_tensordict.set(anchor_key, torch.where(left, position, anchor))
        return next_tensordict

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        out_key, anchor_key = self.out_keys
        position = tensordict_reset.get(self.in_keys[0])[..., :2]
        tensordict_reset.set(out_key, torch.zeros(*tensordict_reset.shape, 1))
        tensordict_reset.set(anchor_key, position.clone())
        return tensordict_reset

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        out_key, anchor_key = self.out_keys
        device = observation_spec.device
        observation_spec[out_key] = Bounded(0.0, 1.0, shape=(*observation_spec.shape, 1), dtype=torch.float32,
                                            device=device)  # fmt: skip
        observation_spec[anchor_key] = Unbounded(shape=(*observation_spec.shape, 2), dtype=torch.float32,
                                                 device=device)  # fmt: skip
        return observation_spec
