"""The previous action as an observation: a one-step memory for an agent that sees one frame."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform


class PreviousAction(Transform):
    """Write ``out_key``: the one-hot of the action that led to this observation (zeros after a
    reset), float32 (..., n_actions). :class:`~abn_torchrl.transforms.SubgoalEncoding` appends it
    to the sub-goal vector when given ``previous_action_key``.

    A greedy one-frame agent in front of an obstacle can alternate left and right turns forever (the
    two views ask for opposite turns); knowing its last action lets it keep turning one way.

    Args:
        n_actions: size of the action space.
        action_key: the action in the input tensordict of a step.
        out_key: the one-hot written.
    """

    def __init__(self, n_actions: int = 3, action_key: str = "action", out_key: str = "previous_action") -> None:
        super().__init__(in_keys=[], out_keys=[out_key])
        self.n_actions = n_actions
        self.action_key = action_key

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict  # set by _step and _reset

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        return tensordict  # a re-transformed observation (e.g. a counterfactual render) keeps its own

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        action = tensordict.get(self.action_key)
        one_hot = torch.nn.functional.one_hot(action.long().reshape(next_tensordict.shape), self.n_actions)
        next_tensordict.set(self.out_keys[0], one_hot.to(torch.float32))
        return next_tensordict

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        tensordict_reset.set(self.out_keys[0], torch.zeros(*tensordict_reset.shape, self.n_actions))
        return tensordict_reset

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        shape = (*observation_spec.shape, self.n_actions)
        observation_spec[self.out_keys[0]] = Bounded(0.0, 1.0, shape=shape, dtype=torch.float32,
                                                     device=observation_spec.device)  # fmt: skip
        return observation_spec
