"""The last actions as an observation: a short memory for an agent that sees one frame."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform


class PreviousAction(Transform):
    """Write ``out_key``: the one-hots of the ``history`` actions that led to this observation, newest
    first (zeros where the episode is younger), float32 (..., history * n_actions).
    :class:`~abn_torchrl.transforms.SubgoalEncoding` appends it to the sub-goal vector when ``out_key`` is
    among its ``append_keys``.

    A greedy one-frame agent in front of an obstacle can alternate left and right turns forever (the
    two views ask for opposite turns); knowing its last action lets it keep turning one way, and a
    longer history lets it see that it is going round in a loop.

    Args:
        n_actions: size of the action space.
        action_key: the action in the input tensordict of a step.
        out_key: the one-hots written.
        history: how many past actions.
    """

    def __init__(
        self, n_actions: int = 3, action_key: str = "action", out_key: str = "previous_action", history: int = 1
    ) -> None:
        if history < 1:
            raise ValueError(f"history must be at least 1, got {history}")
        super().__init__(in_keys=[], out_keys=[out_key])
        self.n_actions = n_actions
        self.action_key = action_key
        self.history = history

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict  # set by _step and _reset

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        return tensordict  # a re-transformed observation (e.g. a counterfactual render) keeps its own

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        action = tensordict.get(self.action_key)
        one_hot = torch.nn.functional.one_hot(action.long().reshape(next_tensordict.shape), self.n_actions)
        older = tensordict.get(self.out_keys[0])[..., : (self.history - 1) * self.n_actions]
        next_tensordict.set(self.out_keys[0], torch.cat([one_hot.to(torch.float32), older], dim=-1))
        return next_tensordict

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        tensordict_reset.set(self.out_keys[0], torch.zeros(*tensordict_reset.shape, self.size))
        return tensordict_reset

    @property
    def size(self) -> int:
        return self.history * self.n_actions

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        shape = (*observation_spec.shape, self.size)
        observation_spec[self.out_keys[0]] = Bounded(0.0, 1.0, shape=shape, dtype=torch.float32,
                                                     device=observation_spec.device)  # fmt: skip
        return observation_spec
