"""VisualBackProp (Bojarski et al., 2018), written from the paper: no library provides it."""

from __future__ import annotations

from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn


def _upscale(mask: torch.Tensor, conv: nn.Conv2d, size: tuple[int, int]) -> torch.Tensor:
    """Transposed convolution with an all-ones kernel of ``conv``'s kernel size, stride and padding,
    with the output padding that lands exactly on ``size`` (the input size of ``conv``)."""
    if conv.dilation != (1, 1) or conv.groups != 1:
        raise ValueError("VisualBackProp supports undilated, ungrouped convolutions only")
    (kh, kw), (sh, sw), padding = conv.kernel_size, conv.stride, conv.padding
    if isinstance(padding, str):
        raise ValueError(f"VisualBackProp needs numeric conv padding, got {padding!r}")
    ph, pw = padding
    h, w = mask.shape[-2:]
    output_padding = (size[0] - ((h - 1) * sh - 2 * ph + kh), size[1] - ((w - 1) * sw - 2 * pw + kw))
    ones = torch.ones(1, 1, kh, kw, dtype=mask.dtype, device=mask.device)
    return F.conv_transpose2d(mask, ones, stride=(sh, sw), padding=(ph, pw), output_padding=output_padding)


def visual_backprop_masks(
    activations: Sequence[torch.Tensor], convs: Sequence[nn.Conv2d], input_size: tuple[int, int]
) -> torch.Tensor:
    """Combine the ReLU outputs of a chain of conv layers into one mask per image.

    Args:
        activations: the ReLU output of each conv layer, shallowest first, each (N, C_i, h_i, w_i).
        convs: the conv layer producing each activation (its kernel size, stride and padding are used).
        input_size: (H, W) of the network input.

    Returns:
        (N, H, W) masks normalised to [0, 1] per image (an all-zero mask stays zero).
    """
    if len(activations) != len(convs) or not activations:
        raise ValueError("VisualBackProp needs one activation per conv layer")
    averaged = [a.mean(dim=1, keepdim=True) for a in activations]
    sizes = [tuple(a.shape[-2:]) for a in averaged[:-1]]
    mask = averaged[-1]
    for i in range(len(averaged) - 1, 0, -1):
        mask = _upscale(mask, convs[i], sizes[i - 1]) * averaged[i - 1]
    mask = _upscale(mask, convs[0], input_size)[:, 0]
    low = mask.flatten(1).min(1).values[:, None, None]
    span = mask.flatten(1).max(1).values[:, None, None] - low
    return torch.where(span > 0, (mask - low) / span.clamp_min(1e-12), torch.zeros_like(mask))


def conv_relu_pairs(network: nn.Module) -> list[tuple[nn.Conv2d, nn.Module]]:
    """Each ``Conv2d`` of ``network`` directly followed by a ``ReLU`` in a ``Sequential``, in forward order."""
    pairs = []
    for module in network.modules():
        if isinstance(module, nn.Sequential):
            children = list(module)
            pairs += [(a, b) for a, b in zip(children, children[1:], strict=False)
                      if isinstance(a, nn.Conv2d) and isinstance(b, nn.ReLU)]  # fmt: skip
    return pairs


class VisualBackProp:
    """VisualBackProp maps of a network's conv layers for a forward call ``network(*inputs)``.

    Args:
        network: the model; its conv layers are the ``Conv2d -> ReLU`` pairs of its ``Sequential``
            blocks (for :class:`~abn_torchrl.modules.NavQNetwork`: the trunk's convolutions and
            the head's convolution on the features), taken in forward order.
        layers: the (conv, relu) pairs to use instead, shallowest first.

    Examples:
        >>> from abn_torchrl.modules import NavQNetwork
        >>> vbp = VisualBackProp(NavQNetwork(in_channels=3))
        >>> vbp(torch.rand(2, 3, 64, 64), torch.zeros(2, 2)).shape
        torch.Size([2, 64, 64])
    """

    def __init__(self, network: nn.Module, layers: Sequence[tuple[nn.Conv2d, nn.Module]] | None = None) -> None:
        self.network = network
        self.layers = list(layers) if layers is not None else conv_relu_pairs(network)
        if not self.layers:
            raise ValueError("VisualBackProp found no Conv2d -> ReLU layers in the network")

    @torch.no_grad()
    def __call__(self, image: torch.Tensor, *other_inputs: torch.Tensor) -> torch.Tensor:
        outputs: dict[int, torch.Tensor] = {}
        hooks = [relu.register_forward_hook(lambda _m, _i, out, i=i: outputs.__setitem__(i, out))
                 for i, (_, relu) in enumerate(self.layers)]  # fmt: skip
        try:
            self.network(image, *other_inputs)
        finally:
            for hook in hooks:
                hook.remove()
        activations = [outputs[i] for i in range(len(self.layers))]
        return visual_backprop_masks(activations, [conv for conv, _ in self.layers], tuple(image.shape[-2:]))
