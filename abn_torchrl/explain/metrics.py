"""Deletion and insertion (Petsiuk et al., 2018, RISE): causal curves and their areas.

Pixels (all channels of a location together) are ranked by saliency, highest first; ties (the
flat, ReLU-zeroed regions of a Grad-CAM map, a constant map) are broken in a random order that is
fixed by ``seed`` (one permutation of the pixel positions, the same for every image), not by raster
position, which would delete the top rows first. *Deletion* moves ``step`` pixels per step from
the image to the substrate (zeros by default); *insertion* moves them from a blurred image
(Gaussian, ``sigma`` 5 px by default) to the image. A faithful map makes deletion fall fast (low
AUC) and insertion rise fast (high AUC).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable

import torch

from abn_torchrl.explain.saliency import gaussian_blur

MODES = ("deletion", "insertion")
INSERTION_BLUR_SIGMA = 5.0


def _check(images: torch.Tensor, saliency: torch.Tensor, mode: str, step: int, substrate: torch.Tensor | None):
    if images.dim() != 4:
        raise ValueError(f"images must be (N, C, H, W), got shape {tuple(images.shape)}")
    n, _, h, w = images.shape
    if tuple(saliency.shape) != (n, h, w):
        raise ValueError(f"saliency must be (N, H, W) = {(n, h, w)} to match the images, got {tuple(saliency.shape)}")
    if not torch.isfinite(saliency).all():
        raise ValueError("saliency has NaN or infinite values")
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    if isinstance(step, bool) or not isinstance(step, numbers.Integral) or step <= 0:
        raise ValueError(f"step must be a positive number of pixels, got {step!r}")
    if substrate is not None and substrate.shape != images.shape:
        raise ValueError(f"substrate must have the images' shape {tuple(images.shape)}, got {tuple(substrate.shape)}")


def causal_curve(
    score_fn: Callable[[torch.Tensor], torch.Tensor],
    images: torch.Tensor,
    saliency: torch.Tensor,
    mode: str,
    step: int,
    substrate: torch.Tensor | None = None,
    *,
    seed: int = 0,
) -> torch.Tensor:
    """Scores along deletion or insertion, with a point at 0 % and at 100 % of the pixels moved.

    Args:
        score_fn: (N, C, H, W) images -> (N,) scores (or (N, K) for K scores at once); the caller
            closes over everything else the model reads (the sub-goals).
        images: (N, C, H, W) inputs.
        saliency: (N, H, W) maps, higher = more important.
        mode: ``"deletion"`` or ``"insertion"``.
        step: pixels moved per step (when it does not divide H * W, the steps are spread evenly,
            each moving at most ``step``, so the points sit at fractions ``i / n_steps``).
        substrate: where pixels go (deletion) or come from (insertion); default zeros for deletion
            and a Gaussian blur of the images for insertion.
        seed: of the random order that breaks ties between equally salient pixels.

    Returns:
        (N, n_steps + 1) scores (or (N, n_steps + 1, K)), ``n_steps = ceil(H * W / step)``.
    """
    _check(images, saliency, mode, step, substrate)
    n, c, h, w = images.shape
    pixels, step = h * w, int(step)
    if substrate is None:
        substrate = torch.zeros_like(images) if mode == "deletion" else gaussian_blur(images, INSERTION_BLUR_SIGMA)
    start, finish = (images, substrate) if mode == "deletion" else (substrate, images)
    shuffle = torch.randperm(pixels, generator=torch.Generator().manual_seed(seed)).to(saliency.device)
    shuffled = torch.argsort(saliency.reshape(n, pixels)[:, shuffle], dim=1, descending=True, stable=True)
    order = shuffle[shuffled]
    rank = torch.empty_like(order).scatter_(1, order, torch.arange(pixels).expand(n, -1))
    start, finish = start.reshape(n, c, pixels), finish.reshape(n, c, pixels)
    scores = []
    with torch.no_grad():
        n_steps = math.ceil(pixels / step)
        for moved in [round(i * pixels / n_steps) for i in range(n_steps + 1)]:
            take = (rank < moved)[:, None, :]
            scores.append(score_fn(torch.where(take, finish, start).reshape(n, c, h, w)))
    return torch.stack(scores, dim=1)


def auc(curves: torch.Tensor) -> torch.Tensor:
    """Area under (N, n_points[, K]) curves by the trapezoid rule over the moved fraction in [0, 1]."""
    if curves.dim() < 2 or curves.shape[1] < 2:
        raise ValueError(f"curves must be (N, n_points >= 2[, K]), got shape {tuple(curves.shape)}")
    return torch.trapezoid(curves, dx=1.0 / (curves.shape[1] - 1), dim=1)
