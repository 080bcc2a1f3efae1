"""The navigation Q-network: a conv trunk, the paper's sub-goal maps, and a Q-value head."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn
from torchrl.data import Categorical
from torchrl.modules import QValueActor

IMAGE_KEY, SUBGOAL_KEY = "image", "subgoal_features"


class SubgoalMaps(nn.Module):
    """Sub-goal scalars -> ``channels`` maps of a given spatial size: a 1x1 convolution and a sigmoid
    over the scalars broadcast to that size (the paper's sub-goal injection)."""

    def __init__(self, n_scalars: int = 2, channels: int = 8) -> None:
        super().__init__()
        self.conv = nn.Conv2d(n_scalars, channels, kernel_size=1)

    def forward(self, scalars: torch.Tensor, size: tuple[int, int]) -> torch.Tensor:
        planes = scalars[..., :, None, None].expand(*scalars.shape, *size)
        return torch.sigmoid(self.conv(planes))


class DuelingLinear(nn.Module):
    """The dueling architecture's last layer (Wang et al., 2016): ``Q = V + A - mean(A)`` from a value
    and an advantage stream on the same hidden vector."""

    def __init__(self, in_features: int, n_actions: int) -> None:
        super().__init__()
        self.value = nn.Linear(in_features, 1)
        self.advantage = nn.Linear(in_features, n_actions)

    def forward(self, hidden: torch.Tensor) -> torch.Tensor:
        advantage = self.advantage(hidden)
        return self.value(hidden) + advantage - advantage.mean(-1, keepdim=True)


class NavQNetwork(nn.Module):
    """Q(image, sub-goal) for the three navigation actions.

    ``features`` is the conv feature map concatenated with the sub-goal maps, the point where the
    attention branch attaches; ``head`` maps it to Q-values. With the default 64 x 64 input the
    trunk's three stride-2 convolutions give an 8 x 8 feature map.

    Args:
        in_channels: image channels (3 rgb, 1 depth, 3 semantic one-hot).
        n_actions: number of Q-values.
        channels: output channels of the trunk's convolutions.
        subgoal_channels: number of sub-goal maps.
        hidden: width of the head's fully connected layer.
        image_size: input side, to size the head.
        subgoal_scalars: length of the sub-goal vector (2, or 5 with the previous action appended).
        dueling: end the head with value and advantage streams (:class:`DuelingLinear`) instead of one layer.

    Examples:
        >>> net = NavQNetwork(in_channels=3)
        >>> net(torch.zeros(5, 3, 64, 64), torch.zeros(5, 2)).shape
        torch.Size([5, 3])
    """

    def __init__(
        self,
        in_channels: int,
        n_actions: int = 3,
        channels: Sequence[int] = (32, 64, 64),
        subgoal_channels: int = 8,
        hidden: int = 256,
        image_size: int = 64,
        subgoal_scalars: int = 2,
        dueling: bool = False,
    ) -> None:
        super().__init__()
        layers, previous = [], in_channels
        for i, width in enumerate(channels):
            kernel = 5 if i == 0 else 3
            layers += [nn.Conv2d(previous, width, kernel, stride=2, padding=kernel // 2), nn.ReLU()]
            previous = width
        self.trunk = nn.Sequential(*layers)
        self.subgoal_maps = SubgoalMaps(subgoal_scalars, subgoal_channels)
        self.feature_channels = previous + subgoal_channels
        with torch.no_grad():
            self.feature_size = tuple(self.trunk(torch.zeros(1, in_channels, image_size, image_size)).shape[-2:])
        self.head = nn.Sequential(
            nn.Conv2d(self.feature_channels, previous, 3, padding=1),
            nn.ReLU(),
            nn.Flatten(),
            nn.Linear(previous * self.feature_size[0] * self.feature_size[1], hidden),
            nn.ReLU(),
            DuelingLinear(hidden, n_actions) if dueling else nn.Linear(hidden, n_actions),
        )

    def features(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        """Conv features concatenated with the sub-goal maps, (..., feature_channels, h, w)."""
        batch = image.shape[:-3]
        conv = self.trunk(image.reshape(-1, *image.shape[-3:]))
        maps = self.subgoal_maps(subgoal.reshape(-1, subgoal.shape[-1]), conv.shape[-2:])
        features = torch.cat([conv, maps], dim=-3)
        return features.reshape(*batch, *features.shape[-3:])

    def q_values(self, features: torch.Tensor) -> torch.Tensor:
        batch = features.shape[:-3]
        return self.head(features.reshape(-1, *features.shape[-3:])).reshape(*batch, -1)

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        return self.q_values(self.features(image, subgoal))


def make_q_actor(network: NavQNetwork, n_actions: int = 3) -> QValueActor:
    """The torchrl actor: reads ``image`` and ``subgoal_features``, writes ``action_value``,
    ``chosen_action_value`` and the greedy ``action`` (a ``Categorical(n_actions)``)."""
    return QValueActor(network, in_keys=[IMAGE_KEY, SUBGOAL_KEY], spec=Categorical(n_actions))
