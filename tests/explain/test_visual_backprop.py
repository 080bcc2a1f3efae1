"""VisualBackProp against a map computed by hand, and on the navigation DQN."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torch import nn

from abn_torchrl.explain.visual_backprop import VisualBackProp, conv_relu_pairs
from abn_torchrl.modules import NavQNetwork


def box_upscale(mask: np.ndarray, kernel: int, stride: int, padding: int, out_size: int) -> np.ndarray:
    """Transposed convolution with an all-ones kernel, by hand: every input cell adds its value to
    the kernel-sized window it came from (in padded coordinates), then the padding is cut off."""
    full = np.zeros((out_size + 2 * padding + kernel, out_size + 2 * padding + kernel))
    for i in range(mask.shape[0]):
        for j in range(mask.shape[1]):
            full[i * stride : i * stride + kernel, j * stride : j * stride + kernel] += mask[i, j]
    return full[padding : padding + out_size, padding : padding + out_size]


def test_matches_a_map_computed_by_hand():
    torch.manual_seed(0)
    net = nn.Sequential(nn.Conv2d(1, 2, 3, stride=2, padding=1), nn.ReLU(), nn.Conv2d(2, 3, 3, stride=2, padding=0),
                        nn.ReLU())  # fmt: skip
    image = torch.rand(1, 1, 11, 11)
    first = torch.relu(net[0](image))  # (1, 2, 6, 6)
    second = torch.relu(net[2](first))  # (1, 3, 2, 2)
    a1, a2 = first.mean(1)[0].detach().numpy(), second.mean(1)[0].detach().numpy()
    mask = box_upscale(a2, 3, 2, 0, 6) * a1
    mask = box_upscale(mask, 3, 2, 1, 11)
    expected = (mask - mask.min()) / (mask.max() - mask.min())
    got = VisualBackProp(net)(image)[0].numpy()
    assert got.shape == (11, 11)
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-6)


def test_matches_by_hand_with_padding_and_output_padding():
    """The real DQN's first layer: 64 -> 32 with kernel 5, stride 2, padding 2, whose transposed
    convolution gives 63 and needs an output padding of 1; then a 3 x 3 stride-2 layer, 32 -> 16."""
    torch.manual_seed(1)
    net = nn.Sequential(nn.Conv2d(2, 3, 5, stride=2, padding=2), nn.ReLU(), nn.Conv2d(3, 4, 3, stride=2, padding=1),
                        nn.ReLU())  # fmt: skip
    image = torch.rand(2, 2, 64, 64)
    first = torch.relu(net[0](image))
    second = torch.relu(net[2](first))
    assert first.shape[-1] == 32 and second.shape[-1] == 16
    assert (32 - 1) * 2 - 2 * 2 + 5 == 63 and (16 - 1) * 2 - 2 * 1 + 3 == 31  # both need output padding 1
    got = VisualBackProp(net)(image).numpy()
    for n in range(2):
        a1, a2 = first[n].mean(0).detach().numpy(), second[n].mean(0).detach().numpy()
        mask = box_upscale(box_upscale(a2, 3, 2, 1, 32) * a1, 5, 2, 2, 64)
        np.testing.assert_allclose(got[n], (mask - mask.min()) / (mask.max() - mask.min()), rtol=1e-5, atol=1e-6)


def test_navigation_dqn_maps_use_the_trunk_and_head_convolutions():
    net = NavQNetwork(in_channels=3, channels=(8, 16, 16), hidden=32, image_size=32).eval()
    layers = conv_relu_pairs(net)
    assert [conv for conv, _ in layers] == [net.trunk[0], net.trunk[2], net.trunk[4], net.head[0]]
    maps = VisualBackProp(net)(torch.rand(4, 3, 32, 32), torch.rand(4, 2))
    assert maps.shape == (4, 32, 32) and torch.isfinite(maps).all()
    assert maps.amin(dim=(1, 2)).eq(0).all() and maps.amax(dim=(1, 2)).eq(1).all()


def test_network_without_relu_convolutions_is_refused():
    with pytest.raises(ValueError, match="no Conv2d -> ReLU"):
        VisualBackProp(nn.Sequential(nn.Flatten(), nn.Linear(4, 2)))
