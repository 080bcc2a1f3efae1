"""The navigation Q-network: a conv trunk, the paper's sub-goal maps, and a Q-value head (optionally recurrent)."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from tensordict.utils import NestedKey
from torch import nn
from torchrl.data import Categorical
from torchrl.envs import EnvBase, InitTracker, Transform, TransformedEnv
from torchrl.modules import GRUModule, QValueActor, QValueModule
from torchrl.modules.utils import get_primers_from_module

IMAGE_KEY, SUBGOAL_KEY = "image", "subgoal_features"
RECURRENT_STATE_KEY = "recurrent_state"  # the GRU's hidden state, carried by the env (InitTracker + primer)
REPLAYED_HIDDEN_OUT_KEY = "replayed_recurrent_state"  # where a loss's pass over sequences puts the GRU's state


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


class SkipReadout(nn.Module):
    """A recurrent network's last layer on the GRU's output and, beside it, the hidden layer the GRU reads."""

    def __init__(self, last: nn.Module) -> None:
        super().__init__()
        self.last = last

    def forward(self, embed: torch.Tensor, memory: torch.Tensor) -> torch.Tensor:
        return self.last(torch.cat([embed, memory], dim=-1))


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
        recurrent_hidden: > 0: a GRU of this many units between the head's hidden layer and its last layer
            (DRQN, Hausknecht & Stone 2015): ``head`` then ends at the hidden layer, ``core`` is the GRU and
            ``out`` the last layer, and :func:`make_q_actor` wires them with torchrl's ``GRUModule``.
        recurrent_skip: the last layer also reads the hidden layer the GRU reads (a skip past it), so the
            one-frame path stays and the GRU adds to it; without it the Q-values come from the GRU's output
            alone, bounded to [-1, 1] per unit.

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
        recurrent_hidden: int = 0,
        recurrent_skip: bool = False,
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
        self.recurrent_hidden, self.recurrent_skip = recurrent_hidden, recurrent_skip
        hidden_layers = [
            nn.Conv2d(self.feature_channels, previous, 3, padding=1),
            nn.ReLU(),
            nn.Flatten(),
            nn.Linear(previous * self.feature_size[0] * self.feature_size[1], hidden),
            nn.ReLU(),
        ]

        def last(width: int) -> nn.Module:  # built after the layers before it: the seeded initialisation stays
            return DuelingLinear(width, n_actions) if dueling else nn.Linear(width, n_actions)

        if recurrent_hidden:
            self.head = nn.Sequential(*hidden_layers)
            self.core = nn.GRU(hidden, recurrent_hidden, batch_first=True)
            self.out = SkipReadout(last(recurrent_hidden + hidden)) if recurrent_skip else last(recurrent_hidden)
        else:
            self.head = nn.Sequential(*hidden_layers, last(hidden))

    def features(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        """Conv features concatenated with the sub-goal maps, (..., feature_channels, h, w)."""
        batch = image.shape[:-3]
        conv = self.trunk(image.reshape(-1, *image.shape[-3:]))
        maps = self.subgoal_maps(subgoal.reshape(-1, subgoal.shape[-1]), conv.shape[-2:])
        features = torch.cat([conv, maps], dim=-3)
        return features.reshape(*batch, *features.shape[-3:])

    def q_values(self, features: torch.Tensor) -> torch.Tensor:
        """Q-values from :meth:`features` (one-frame networks: a recurrent one's also depend on its hidden state)."""
        if self.recurrent_hidden:
            raise TypeError("a recurrent NavQNetwork's Q-values depend on its hidden state: run make_q_actor(network)")
        return self._head(features)

    def _head(self, features: torch.Tensor) -> torch.Tensor:
        batch = features.shape[:-3]
        return self.head(features.reshape(-1, *features.shape[-3:])).reshape(*batch, -1)

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        """Q-values; for a recurrent network the head's hidden layer, the GRU's input."""
        return self._head(self.features(image, subgoal))


def make_q_actor(
    network: NavQNetwork, n_actions: int = 3, hidden_out_key: NestedKey = ("next", RECURRENT_STATE_KEY)
) -> QValueActor | TensorDictSequential:
    """The torchrl actor: reads ``image`` and ``subgoal_features``, writes ``action_value``,
    ``chosen_action_value`` and the greedy ``action`` (a ``Categorical(n_actions)``).

    A recurrent network's actor also reads ``recurrent_state`` and ``is_init`` and writes the GRU's new state
    to ``hidden_out_key``: one step at a time by default, a (B, T) batch of sequences under torchrl's
    ``set_recurrent_mode(True)``. Its env needs :func:`carry_recurrent_state`. A loss over replayed sequences
    takes another ``hidden_out_key`` (:data:`REPLAYED_HIDDEN_OUT_KEY`): in recurrent mode the GRU writes zeros
    but at each sequence's end, which must not replace the stored ``("next", "recurrent_state")`` that the
    target's pass starts from."""
    spec = Categorical(n_actions)
    if not network.recurrent_hidden:
        return QValueActor(network, in_keys=[IMAGE_KEY, SUBGOAL_KEY], spec=spec)
    gru_keys = {"in_keys": ["embed", RECURRENT_STATE_KEY, "is_init"], "out_keys": ["embed_out", hidden_out_key]}
    return TensorDictSequential(
        TensorDictModule(network, in_keys=[IMAGE_KEY, SUBGOAL_KEY], out_keys=["embed"]),
        GRUModule(gru=network.core, **gru_keys),
        TensorDictModule(
            network.out,
            in_keys=["embed", "embed_out"] if network.recurrent_skip else ["embed_out"],
            out_keys=["action_value"],
        ),
        QValueModule(spec=spec),
    )


def recurrent_state_transforms(actor: TensorDictSequential | QValueActor) -> list[Transform]:
    """What a recurrent ``actor``'s env must add (fresh instances): ``InitTracker`` (``is_init``, which zeroes the
    hidden state at a reset) and the GRU's ``TensorDictPrimer`` (``recurrent_state`` in the specs, so a rollout
    carries it from step to step). None for a one-frame actor."""
    primer = get_primers_from_module(actor, warn=False)
    return [] if primer is None else [InitTracker(), primer]


def carry_recurrent_state(env: EnvBase, actor: TensorDictSequential | QValueActor) -> EnvBase:
    """``env`` with :func:`recurrent_state_transforms` of ``actor`` appended (a one-frame actor's: as it is)."""
    transforms = recurrent_state_transforms(actor)
    if transforms:
        env = env if isinstance(env, TransformedEnv) else TransformedEnv(env)
        for transform in transforms:
            env.append_transform(transform)
    return env
