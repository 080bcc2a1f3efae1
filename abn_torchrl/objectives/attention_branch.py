"""AttentionBranchLoss: train an attention branch to choose the frozen DQN's actions."""

from __future__ import annotations

from dataclasses import dataclass

import torch.nn.functional as F
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import dispatch
from tensordict.utils import NestedKey
from torchrl.objectives.common import LossModule

from abn_torchrl.modules.attention_branch import AttentionBranch


class AttentionBranchLoss(LossModule):
    """Cross-entropy between the attention branch's output and the one-hot argmax of the frozen
    DQN's Q-values (the paper's L_ab), or with a ``temperature`` the KL divergence from
    softmax(Q / temperature) to it (policy distillation, Rusu et al. 2016).

    The loss reads the frozen DQN's feature map (``dqn_features``) and Q-values (``action_value``)
    from the tensordict, where the dataset stores them; the DQN itself is no part of the loss.

    Args:
        branch: the attention branch to train.
        temperature: 0 (the paper's): the one-hot argmax is the label; > 0: the label is
            softmax(Q / temperature), which keeps how close the DQN's other actions came.

    Examples:
        >>> dqn = NavQNetwork(in_channels=3)
        >>> loss = AttentionBranchLoss(AttentionBranch(dqn.feature_channels))
        >>> with torch.no_grad():
        ...     features = dqn.features(torch.rand(8, 3, 64, 64), torch.rand(8, 2))
        >>> data = TensorDict({"dqn_features": features, "action_value": dqn.q_values(features)}, batch_size=[8])
        >>> sorted(loss(data).keys())
        ['agreement', 'entropy', 'loss_attention']
    """

    @dataclass
    class _AcceptedKeys:
        """Tensordict keys the loss reads.

        Attributes:
            features (NestedKey): the frozen DQN's feature map, the branch's input. Defaults to
                ``"dqn_features"``.
            action_value (NestedKey): the frozen DQN's Q-values, whose argmax is the label.
                Defaults to ``"action_value"``.
        """

        features: NestedKey = "dqn_features"
        action_value: NestedKey = "action_value"

    tensor_keys: _AcceptedKeys
    default_keys = _AcceptedKeys
    out_keys = ["loss_attention", "agreement", "entropy"]

    def __init__(self, branch: AttentionBranch, temperature: float = 0.0) -> None:
        if temperature < 0:
            raise ValueError(f"temperature must be non-negative (0: the argmax label), got {temperature!r}")
        super().__init__()
        self.branch = branch
        self.temperature = temperature
        self._in_keys = None

    def _set_in_keys(self) -> None:
        self._in_keys = [self.tensor_keys.features, self.tensor_keys.action_value]

    @property
    def in_keys(self) -> list[NestedKey]:
        if self._in_keys is None:
            self._set_in_keys()
        return self._in_keys

    @dispatch
    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        """Returns ``loss_attention`` plus detached ``agreement`` (share of states where the branch's
        argmax is the DQN's) and ``entropy`` (mean entropy of the branch's action distribution)."""
        q_values = tensordict[self.tensor_keys.action_value]
        label = q_values.argmax(-1)
        logits, _ = self.branch(tensordict[self.tensor_keys.features])
        logits_flat = logits.reshape(-1, logits.shape[-1])
        if self.temperature > 0:
            target = (q_values / self.temperature).reshape(logits_flat.shape).log_softmax(-1)
            loss = F.kl_div(logits_flat.log_softmax(-1), target, log_target=True, reduction="batchmean")
        else:
            loss = F.cross_entropy(logits_flat, label.reshape(-1))
        log_probs = logits.detach().log_softmax(-1)
        return TensorDict(
            {
                "loss_attention": loss,
                "agreement": (logits.detach().argmax(-1) == label).float().mean(),
                "entropy": -(log_probs.exp() * log_probs).sum(-1).mean(),
            },
            batch_size=[],
        )
