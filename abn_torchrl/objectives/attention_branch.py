"""AttentionBranchLoss: train an attention branch to choose the frozen DQN's actions."""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import dispatch
from tensordict.utils import NestedKey
from torchrl.objectives.common import LossModule

from abn_torchrl.modules.attention_branch import AttentionBranch
from abn_torchrl.modules.q_network import NavQNetwork


class AttentionBranchLoss(LossModule):
    """Cross-entropy between the attention branch's output and the one-hot argmax of the frozen
    DQN's Q-values (the paper's L_ab).

    The Q-values are read from the tensordict (``action_value`` by default); when they are absent,
    the frozen DQN computes them under ``no_grad``. The branch reads the DQN's feature map, taken
    from the tensordict when present (``dqn_features``) or computed under ``no_grad``. The DQN is
    not a submodule: its parameters are not in ``loss.parameters()`` and are never changed.

    Args:
        branch: the attention branch to train.
        dqn: the trained, frozen Q-network whose decisions the branch learns.

    Examples:
        >>> dqn = NavQNetwork(in_channels=3)
        >>> branch = AttentionBranch(dqn.feature_channels)
        >>> loss = AttentionBranchLoss(branch, dqn)
        >>> data = TensorDict({"image": torch.rand(8, 3, 64, 64), "subgoal_features": torch.rand(8, 2)},
        ...                   batch_size=[8])
        >>> sorted(loss(data).keys())
        ['agreement', 'entropy', 'loss_attention']
    """

    @dataclass
    class _AcceptedKeys:
        """Tensordict keys the loss reads.

        Attributes:
            image (NestedKey): the network image. Defaults to ``"image"``.
            subgoal (NestedKey): the encoded sub-goal. Defaults to ``"subgoal_features"``.
            action_value (NestedKey): the frozen DQN's Q-values; computed when missing.
                Defaults to ``"action_value"``.
            features (NestedKey): the frozen DQN's feature map (a stored dataset may hold it, since
                it never changes); computed from image and sub-goal when missing. Defaults to
                ``"dqn_features"``.
        """

        image: NestedKey = "image"
        subgoal: NestedKey = "subgoal_features"
        action_value: NestedKey = "action_value"
        features: NestedKey = "dqn_features"

    tensor_keys: _AcceptedKeys
    default_keys = _AcceptedKeys
    out_keys = ["loss_attention", "agreement", "entropy"]

    def __init__(self, branch: AttentionBranch, dqn: NavQNetwork) -> None:
        super().__init__()
        self.branch = branch
        dqn.eval()
        for parameter in dqn.parameters():
            parameter.requires_grad_(False)
        self.__dict__["dqn"] = dqn  # not registered: the teacher stays out of parameters() and state_dict()
        self._in_keys = None

    def _set_in_keys(self) -> None:
        self._in_keys = [self.tensor_keys.image, self.tensor_keys.subgoal, self.tensor_keys.action_value]

    @property
    def in_keys(self) -> list[NestedKey]:
        if self._in_keys is None:
            self._set_in_keys()
        return self._in_keys

    @in_keys.setter
    def in_keys(self, values) -> None:
        self._in_keys = values

    def set_keys(self, **kwargs) -> None:
        super().set_keys(**kwargs)
        self._in_keys = None

    @dispatch
    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        """Returns ``loss_attention`` plus detached ``agreement`` (share of states where the branch's
        argmax is the DQN's) and ``entropy`` (mean entropy of the branch's action distribution)."""
        with torch.no_grad():
            features = tensordict.get(self.tensor_keys.features, None)
            if features is None:
                image = tensordict.get(self.tensor_keys.image)
                features = self.dqn.features(image, tensordict.get(self.tensor_keys.subgoal))
            q_values = tensordict.get(self.tensor_keys.action_value, None)
            if q_values is None:
                q_values = self.dqn.q_values(features)
        label = q_values.argmax(-1)
        logits, _ = self.branch(features)
        loss = F.cross_entropy(logits.reshape(-1, logits.shape[-1]), label.reshape(-1))
        log_probs = logits.detach().log_softmax(-1)
        return TensorDict(
            {
                "loss_attention": loss,
                "agreement": (logits.detach().argmax(-1) == label).float().mean(),
                "entropy": -(log_probs.exp() * log_probs).sum(-1).mean(),
            },
            batch_size=[],
        )
