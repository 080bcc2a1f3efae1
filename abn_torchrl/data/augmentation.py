"""DrQ's augmentation of replayed images (Kostrikov, Yarats and Fergus, 2021): random shifts.

Each replayed image is padded by ``pad`` pixels (edge pixels repeated) and cropped back to its size at a random
offset, so the Q-network sees the same state a few pixels off in each direction; the observation and the next
observation of a transition get independent shifts (DrQ with K = M = 1, as its DQN variant). DrQ's Atari and
DeepMind Control agents use ``pad`` 4 at 84 px.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from tensordict import TensorDictBase


def random_shift(images: torch.Tensor, pad: int) -> torch.Tensor:
    """``images`` (..., C, H, W), each moved by up to ``pad`` pixels along each axis (an independent draw from
    torch's RNG per image; the channels of one image, e.g. stacked frames, move together)."""
    if pad == 0:
        return images
    *_, channels, height, width = images.shape
    flat = images.reshape(-1, channels, height, width)
    padded = F.pad(flat, (pad, pad, pad, pad), mode="replicate")
    n = flat.shape[0]
    top, left = torch.randint(0, 2 * pad + 1, (2, n), device=images.device)
    rows = top[:, None] + torch.arange(height, device=images.device)
    cols = left[:, None] + torch.arange(width, device=images.device)
    # advanced indices around a slice: the result is (n, H, W, C)
    crops = padded[torch.arange(n, device=images.device)[:, None, None], :, rows[:, :, None], cols[:, None, :]]
    return crops.permute(0, 3, 1, 2).reshape(images.shape)


def shift_images(batch: TensorDictBase, keys: list, pad: int) -> TensorDictBase:
    """``batch`` with each of its image ``keys`` randomly shifted by up to ``pad`` pixels, in place."""
    for key in keys:
        batch.set(key, random_shift(batch.get(key), pad))
    return batch
