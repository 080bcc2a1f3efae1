"""SegNet (Badrinarayanan et al., 2017): the semantic segmentation that turns camera RGB into class ids."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn


def _conv_block(in_channels: int, out_channels: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(in_channels, out_channels, 3, padding=1, bias=False),
        nn.BatchNorm2d(out_channels),
        nn.ReLU(inplace=True),
    )


class SegNet(nn.Module):
    """Encoder-decoder segmentation network with pooling-index unpooling.

    Each encoder stage is ``convs_per_stage`` conv-BN-ReLU blocks and a 2x2 max-pool that keeps
    the argmax indices; each decoder stage mirrors one encoder stage: ``nn.MaxUnpool2d`` with that
    stage's indices (a sparse map holding each maximum at its original position), then conv-BN-ReLU
    blocks that densify it. A 3x3 convolution gives one score map per class at the input size.

    Args:
        in_channels: image channels (3 for RGB).
        n_classes: number of classes (3: floor, wall, furniture).
        channels: widths of the encoder stages; the input side must divide by ``2 ** len(channels)``.
        convs_per_stage: conv-BN-ReLU blocks per stage.

    Examples:
        >>> net = SegNet(channels=(8, 16))
        >>> net(torch.zeros(2, 3, 32, 32)).shape
        torch.Size([2, 3, 32, 32])
    """

    def __init__(
        self, in_channels: int = 3, n_classes: int = 3, channels: Sequence[int] = (16, 32, 64), convs_per_stage: int = 2
    ) -> None:
        super().__init__()
        if not channels or convs_per_stage < 1:
            raise ValueError(f"need at least one stage and one conv per stage, got {channels}, {convs_per_stage}")
        self.channels = tuple(channels)
        self.convs_per_stage = convs_per_stage
        self.n_classes = n_classes
        widths = (in_channels, *self.channels)
        self.encoder = nn.ModuleList(
            nn.Sequential(
                *[_conv_block(widths[i] if j == 0 else widths[i + 1], widths[i + 1]) for j in range(convs_per_stage)]
            )
            for i in range(len(self.channels))
        )
        out_widths = (self.channels[0], *self.channels[:-1])  # decoder stage i ends at the width above it
        self.decoder = nn.ModuleList(
            nn.Sequential(
                *[_conv_block(self.channels[i], self.channels[i]) for _ in range(convs_per_stage - 1)],
                _conv_block(self.channels[i], out_widths[i]),
            )
            for i in range(len(self.channels))
        )
        self.pool = nn.MaxPool2d(2, stride=2, return_indices=True)
        self.unpool = nn.MaxUnpool2d(2, stride=2)
        self.classifier = nn.Conv2d(self.channels[0], n_classes, 3, padding=1)

    @property
    def divisor(self) -> int:
        """The input side must be a multiple of this."""
        return 2 ** len(self.channels)

    def forward(self, image: torch.Tensor) -> torch.Tensor:
        """Class scores (N, n_classes, H, W) of images (N, C, H, W) in [0, 1]."""
        h, w = image.shape[-2:]
        if h % self.divisor or w % self.divisor:
            raise ValueError(
                f"SegNet with {len(self.channels)} stages needs sides divisible by {self.divisor}, got {h}x{w}"
            )
        x, skips = image - 0.5, []
        for stage in self.encoder:
            x = stage(x)
            size = x.shape[-2:]
            x, indices = self.pool(x)
            skips.append((indices, size))
        for i in reversed(range(len(self.decoder))):
            indices, size = skips[i]
            x = self.decoder[i](self.unpool(x, indices, output_size=size))
        return self.classifier(x)

    @torch.no_grad()
    def predict(self, rgb: torch.Tensor) -> torch.Tensor:
        """Class ids uint8 (..., H, W) of uint8 RGB images (..., H, W, 3), the simulator's ``semantic`` format."""
        *batch, h, w, _ = rgb.shape
        image = rgb.reshape(-1, h, w, 3).movedim(-1, 1).to(torch.float32) / 255.0
        return self(image).argmax(1).to(torch.uint8).reshape(*batch, h, w)
