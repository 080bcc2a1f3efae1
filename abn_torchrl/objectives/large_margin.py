"""LargeMarginLoss: DQfD's supervised loss on demonstrated actions (Hester et al. 2018)."""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModule
from tensordict.utils import NestedKey
from torchrl.objectives.common import LossModule


class LargeMarginLoss(LossModule):
    """``max_a [Q(s, a) + l(a_E, a)] - Q(s, a_E)`` averaged over a batch of demonstrated transitions, with
    ``l(a_E, a) = margin`` for every action but the demonstrated ``a_E`` (DQfD's J_E, eq. 2).

    It pushes the demonstrated action's Q-value at least ``margin`` above every other action's, which the TD
    loss alone cannot do: demonstrations never show what the other actions lead to. The value network is the
    one a ``DQNLoss`` trains (the same parameters), so the two losses add up.

    Args:
        value_network: the Q-value actor; it reads the observation keys and writes ``action_value``.
        margin: the margin ``l`` (DQfD: 0.8).

    Examples:
        >>> actor = make_q_actor(NavQNetwork(in_channels=3))
        >>> loss = LargeMarginLoss(actor, margin=0.8)
        >>> data = TensorDict({"image": torch.rand(4, 3, 64, 64), "subgoal_features": torch.rand(4, 2),
        ...                    "action": torch.tensor([0, 1, 2, 0])}, batch_size=[4])
        >>> sorted(loss(data).keys())
        ['demo_agreement', 'loss_margin']
    """

    @dataclass
    class _AcceptedKeys:
        """Tensordict keys the loss reads.

        Attributes:
            action (NestedKey): the demonstrated action (categorical). Defaults to ``"action"``.
            action_value (NestedKey): the Q-values the value network writes. Defaults to ``"action_value"``.
        """

        action: NestedKey = "action"
        action_value: NestedKey = "action_value"

    tensor_keys: _AcceptedKeys
    default_keys = _AcceptedKeys
    out_keys = ["loss_margin", "demo_agreement"]

    def __init__(self, value_network: TensorDictModule, margin: float = 0.8) -> None:
        if not margin > 0:
            raise ValueError(f"margin must be positive, got {margin!r}")
        super().__init__()
        self.value_network = value_network
        self.margin = margin
        self._in_keys = None

    def _set_in_keys(self) -> None:
        self._in_keys = [*self.value_network.in_keys, self.tensor_keys.action]

    @property
    def in_keys(self) -> list[NestedKey]:
        if self._in_keys is None:
            self._set_in_keys()
        return self._in_keys

    def forward(self, tensordict: TensorDictBase) -> TensorDict:
        """Returns ``loss_margin`` and the detached ``demo_agreement`` (share of transitions whose greedy action is
        the demonstrated one)."""
        expert = tensordict.get(self.tensor_keys.action).long().reshape(-1)
        values = self.value_network(tensordict.select(*self.value_network.in_keys).clone(False))
        q = values.get(self.tensor_keys.action_value).reshape(expert.numel(), -1)
        bonus = self.margin * (1.0 - F.one_hot(expert, q.shape[-1]).to(q.dtype))
        loss = (q + bonus).max(dim=-1).values - q.gather(-1, expert[:, None]).squeeze(-1)
        agreement = (q.argmax(dim=-1) == expert).to(torch.float32).mean()
        return TensorDict({"loss_margin": loss.mean(), "demo_agreement": agreement.detach()}, batch_size=[])
