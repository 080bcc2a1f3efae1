"""The attention branch on a frozen DQN, and the explained policy (action and map in one forward)."""

from __future__ import annotations

import copy
import functools
from collections.abc import Sequence

import torch
import torch.nn.functional as F
from tensordict.nn import TensorDictModule
from torch import nn
from torch.nn.utils.fusion import fuse_conv_bn_eval

from abn_torchrl.modules.q_network import IMAGE_KEY, SUBGOAL_KEY, NavQNetwork

MAP_VARIANTS = ("mean", "action")


class AttentionBranch(nn.Module):
    """Conv layers (batch norm, ReLU) on the DQN's feature map ending in one channel per action;
    global average pooling gives the action logits. The attention map is the mean of those k
    channels (the paper's choice), or the channel of the chosen action.

    Args:
        in_channels: channels of the DQN feature map (conv features + sub-goal maps).
        n_actions: k, the number of actions.
        hidden: widths of the 3x3 conv layers before the final 1x1 conv to k channels.
    """

    def __init__(self, in_channels: int, n_actions: int = 3, hidden: Sequence[int] = (32,)) -> None:
        super().__init__()
        layers, previous = [], in_channels
        for width in hidden:
            layers += [nn.Conv2d(previous, width, 3, padding=1), nn.BatchNorm2d(width), nn.ReLU()]
            previous = width
        layers += [nn.Conv2d(previous, n_actions, 1), nn.BatchNorm2d(n_actions), nn.ReLU()]
        self.layers = nn.Sequential(*layers)

    def forward(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``features`` (..., C, h, w) -> (logits (..., k), action maps (..., k, h, w))."""
        batch = features.shape[:-3]
        maps = self.layers(features.reshape(-1, *features.shape[-3:]))
        logits = maps.mean(dim=(-2, -1))
        return logits.reshape(*batch, -1), maps.reshape(*batch, *maps.shape[-3:])

    def fused(self) -> AttentionBranch:
        """An eval-mode copy with every batch norm folded into the convolution before it: the same outputs
        (to float rounding) in fewer operations, a snapshot of the current weights."""
        copied = copy.deepcopy(self).eval()
        layers = list(copied.layers)
        folded = []
        for layer in layers:
            if isinstance(layer, nn.BatchNorm2d) and folded and isinstance(folded[-1], nn.Conv2d):
                folded[-1] = fuse_conv_bn_eval(folded[-1], layer)
            else:
                folded.append(layer)
        copied.layers = nn.Sequential(*folded)
        return copied


def attention_map(action_maps: torch.Tensor, variant: str = "mean", action: torch.Tensor | None = None) -> torch.Tensor:
    """The raw (h, w) attention map: mean over the k action channels, or the ``action`` channel."""
    if variant == "mean":
        return action_maps.mean(dim=-3)
    if variant == "action":
        if action is None:
            raise ValueError("the 'action' map variant needs the chosen action")
        index = action.long()[..., None, None, None].expand(*action.shape, 1, *action_maps.shape[-2:])
        return action_maps.gather(-3, index).squeeze(-3)
    raise ValueError(f"map variant must be one of {MAP_VARIANTS}, got {variant!r}")


@functools.lru_cache(maxsize=16)
def _linear_interpolation(n: int, size: int) -> torch.Tensor:
    """(size, n): 1-D linear upsampling as a matrix (``align_corners=False``, as ``F.interpolate``)."""
    return F.interpolate(torch.eye(n)[:, None, :], size=size, mode="linear", align_corners=False)[:, 0, :].T


def upsample(raw_map: torch.Tensor, size: int) -> torch.Tensor:
    """Bilinear upsampling of (..., h, w) maps to (..., size, size): ``F.interpolate``'s bilinear, done as
    two small matrix products (bilinear is separable), which is cheaper for one map."""
    rows = _linear_interpolation(raw_map.shape[-2], size).to(raw_map)
    columns = _linear_interpolation(raw_map.shape[-1], size).to(raw_map)
    return rows @ raw_map @ columns.T


class ExplainedQNetwork(nn.Module):
    """The DQN and its attention branch in one forward pass (the caller freezes the DQN if it wants it frozen).

    Returns the DQN's ``action_value`` and greedy ``action`` (exactly the DQN's), its
    ``chosen_action_value``, the branch's ``attention_logits`` and ``attention_probs``, the raw
    ``attention_map_raw`` (h x w) and ``attention_map`` upsampled to the input size.
    """

    def __init__(self, dqn: NavQNetwork, branch: AttentionBranch, variant: str = "mean") -> None:
        super().__init__()
        if variant not in MAP_VARIANTS:
            raise ValueError(f"map variant must be one of {MAP_VARIANTS}, got {variant!r}")
        self.dqn, self.branch, self.variant = dqn, branch, variant

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> tuple[torch.Tensor, ...]:
        q_values, (logits, action_maps) = self.heads(self.dqn.features(image, subgoal))
        chosen, action = q_values.max(-1)  # the first maximum, as argmax
        raw = attention_map(action_maps, self.variant, action)
        return q_values, action, chosen[..., None], logits, logits.softmax(-1), raw, upsample(raw, image.shape[-1])

    def heads(self, features: torch.Tensor) -> tuple[torch.Tensor, tuple[torch.Tensor, torch.Tensor]]:
        """The Q-values and the branch's (logits, action maps) on the DQN's feature map."""
        return self.dqn.q_values(features), self.branch(features)


class SharedConvExplainedQNetwork(ExplainedQNetwork):
    """:class:`ExplainedQNetwork` whose Q head and branch run their first convolutions as one: both read the
    feature map with the same kernel and are each followed by a ReLU, so stacking their filters gives the
    same outputs in one call (at batch 1 a convolution's cost is mostly per call). It holds a snapshot of
    both convolutions' weights and shares the rest of the DQN."""

    def __init__(self, dqn: NavQNetwork, branch: AttentionBranch, variant: str = "mean") -> None:
        super().__init__(dqn, branch, variant)
        if not shares_first_conv(dqn, branch):
            raise ValueError("the Q head and the branch must start with the same convolution, each then a ReLU")
        head_conv, branch_conv = dqn.head[0], branch.layers[0]
        self.split = (head_conv.out_channels, branch_conv.out_channels)
        self.first_conv = nn.Conv2d(
            head_conv.in_channels, sum(self.split), head_conv.kernel_size, head_conv.stride, head_conv.padding,
            head_conv.dilation, padding_mode=head_conv.padding_mode,
        )  # fmt: skip
        with torch.no_grad():
            self.first_conv.weight.copy_(torch.cat([head_conv.weight, branch_conv.weight]))
            self.first_conv.bias.copy_(torch.cat([head_conv.bias, branch_conv.bias]))
        self.first_conv.requires_grad_(False)
        self.head_rest, self.branch_rest = dqn.head[2:], branch.layers[2:]

    def heads(self, features: torch.Tensor) -> tuple[torch.Tensor, tuple[torch.Tensor, torch.Tensor]]:
        batch = features.shape[:-3]
        hidden = F.relu(self.first_conv(features.reshape(-1, *features.shape[-3:])))
        head_hidden, branch_hidden = hidden.split(self.split, dim=-3)
        action_maps = self.branch_rest(branch_hidden)
        logits = action_maps.mean(dim=(-2, -1))  # the branch's global average pooling
        q_values = self.head_rest(head_hidden).reshape(*batch, -1)
        return q_values, (logits.reshape(*batch, -1), action_maps.reshape(*batch, *action_maps.shape[-3:]))


def shares_first_conv(dqn: NavQNetwork, branch: AttentionBranch) -> bool:
    """Whether the Q head and the (batch-norm-free) branch start with ungrouped convolutions of one shape on
    the same input, each with a bias and followed by a ReLU."""
    head, layers = dqn.head, branch.layers
    if len(layers) < 3 or not all(isinstance(m, nn.Conv2d) for m in (head[0], layers[0])):
        return False
    if not all(isinstance(m, nn.ReLU) for m in (head[1], layers[1])):
        return False
    shape = ("in_channels", "kernel_size", "stride", "padding", "dilation", "groups", "padding_mode")
    same_shape = all(getattr(head[0], key) == getattr(layers[0], key) for key in shape)
    ungrouped = head[0].groups == 1  # stacked output channels of a grouped convolution would read other inputs
    return same_shape and ungrouped and head[0].bias is not None and layers[0].bias is not None


EXPLAINED_OUT_KEYS = [
    "action_value", "action", "chosen_action_value", "attention_logits", "attention_probs", "attention_map_raw",
    "attention_map",
]  # fmt: skip


def make_explained_policy(dqn: NavQNetwork, branch: AttentionBranch, variant: str = "mean") -> TensorDictModule:
    """A TensorDictModule (``image``, ``subgoal_features`` -> :data:`EXPLAINED_OUT_KEYS`), in eval
    mode, usable as the policy of ``env.rollout`` and torchrl collectors. It runs the branch
    :meth:`~AttentionBranch.fused`, with its first convolution stacked onto the Q head's where their
    shapes allow (:class:`SharedConvExplainedQNetwork`), so it holds a snapshot of the branch's weights
    and of the head's first convolution: build it again after training either further."""
    fused = branch.fused()
    network = (SharedConvExplainedQNetwork if shares_first_conv(dqn, fused) else ExplainedQNetwork)(dqn, fused, variant)
    module = TensorDictModule(network, in_keys=[IMAGE_KEY, SUBGOAL_KEY], out_keys=EXPLAINED_OUT_KEYS)
    return module.eval()
