"""QEnsemble: several one-frame navigation Q-networks acting as one, on the mean of their Q-values."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from abn_torchrl.modules.q_network import NavQNetwork


class QEnsemble(nn.Module):
    """The mean Q-values of ``members`` (one-frame :class:`NavQNetwork` s that read the same inputs): its greedy
    action is the one the members value most on average, as in the evaluation of bootstrapped DQN's heads
    (Osband et al., 2016, by their vote) or an ensemble of independently trained agents."""

    recurrent_hidden = 0  # what make_q_actor reads: an ensemble of one-frame networks is one-frame too

    def __init__(self, members: Sequence[NavQNetwork]) -> None:
        super().__init__()
        if len(members) < 2:
            raise ValueError(f"an ensemble needs at least two Q-networks, got {len(members)}")
        if any(member.recurrent_hidden for member in members):
            raise ValueError("an ensemble averages one-frame Q-networks; a recurrent one's Q-values need its state")
        self.members = nn.ModuleList(members)

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        return torch.stack([member(image, subgoal) for member in self.members]).mean(0)
