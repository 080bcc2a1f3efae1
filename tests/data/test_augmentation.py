"""DrQ's random shift: a crop of the edge-padded image at an offset of at most ``pad``, drawn per image."""

from __future__ import annotations

import torch
import torch.nn.functional as F

from abn_torchrl.data import random_shift


def offsets_of(shifted: torch.Tensor, images: torch.Tensor, pad: int) -> list[tuple[int, int]]:
    """The crop offset of each shifted image in its padded original (noise images: exactly one matches)."""
    padded = F.pad(images, (pad,) * 4, mode="replicate")
    height, width = images.shape[-2:]
    found = []
    for crop, source in zip(shifted, padded, strict=True):
        matches = [(top, left) for top in range(2 * pad + 1) for left in range(2 * pad + 1)
                   if torch.equal(crop, source[:, top : top + height, left : left + width])]  # fmt: skip
        assert len(matches) == 1
        found.append(matches[0])
    return found


def test_each_image_is_its_padded_self_cropped_at_an_offset_within_pad_and_every_offset_occurs():
    torch.manual_seed(0)
    images = torch.rand(400, 3, 8, 8)
    shifted = random_shift(images, 2)
    assert shifted.shape == images.shape
    offsets = offsets_of(shifted, images, 2)
    assert set(offsets) == {(top, left) for top in range(5) for left in range(5)}  # 25 offsets over 400 draws
    assert offsets.count((2, 2)) < 50  # the unshifted crop is one offset among 25, not the rule


def test_stacked_channels_move_together_and_leading_dims_are_kept():
    torch.manual_seed(1)
    images = torch.rand(4, 5, 2, 6, 6)  # e.g. (sequences, steps, stacked frames, H, W)
    shifted = random_shift(images, 1)
    assert shifted.shape == images.shape
    flat, source = shifted.reshape(-1, 2, 6, 6), images.reshape(-1, 2, 6, 6)
    per_channel = [offsets_of(flat[:, [c]], source[:, [c]], 1) for c in range(2)]
    assert per_channel[0] == per_channel[1]
    assert len(set(per_channel[0])) > 1  # the 20 images are shifted independently


def test_no_pad_leaves_the_images_as_they_are():
    images = torch.rand(3, 1, 4, 4)
    assert random_shift(images, 0) is images
