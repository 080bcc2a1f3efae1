"""Saliency methods for the navigation DQN, all ``(images, subgoals) -> maps (N, H, W)``.

The explained decision is the frozen DQN's greedy action; only the image is attributed or
perturbed, never the sub-goal. ``attention`` / ``attention_action`` are the attention branch's maps
(the paper's channel mean, and the chosen action's channel); ``visual_backprop`` is
:mod:`abn_torchrl.explain.visual_backprop`; Grad-CAM, SmoothGrad and Integrated Gradients come from
captum; ``perturbation`` is Greydanus et al. (2018) on the Q-vector; ``edges`` (the image's gradient
magnitude, which never looks at the DQN: Adebayo et al., 2018, found many maps resemble it) and
``random`` are the model-free floors.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np
import torch
import torch.nn.functional as F
from captum.attr import IntegratedGradients, LayerAttribution, LayerGradCam, NoiseTunnel, Saliency
from scipy.ndimage import gaussian_filter, sobel

from abn_torchrl.explain.visual_backprop import VisualBackProp
from abn_torchrl.modules import AttentionBranch, ExplainedQNetwork, NavQNetwork

SaliencyFn = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]
METHODS = ("attention", "attention_action", "visual_backprop", "grad_cam", "smoothgrad", "integrated_gradients",
           "perturbation", "edges", "random")  # fmt: skip
NEEDS_BRANCH = ("attention", "attention_action")


def gaussian_blur(images: torch.Tensor, sigma: float) -> torch.Tensor:
    """Gaussian blur of (N, C, H, W) images over H and W (``sigma`` in pixels), by
    ``scipy.ndimage.gaussian_filter`` with mirror padding (torch's ``reflect``).

    The kernel reaches ``ceil(3 * sigma)`` pixels each side; on an image too small for that (the
    padding must be shorter than the side), it is cut to ``side - 1`` pixels and renormalised."""
    if sigma <= 0:
        return images
    if images.dim() != 4:
        raise ValueError(f"images must be (N, C, H, W), got shape {tuple(images.shape)}")
    radius = [min(max(1, math.ceil(3 * sigma)), side - 1) for side in images.shape[-2:]]
    blurred = gaussian_filter(images.detach().cpu().numpy(), sigma, mode="mirror", radius=radius, axes=(-2, -1))
    return torch.from_numpy(blurred).to(images.device)


def greedy_action(dqn: NavQNetwork, images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
    with torch.no_grad():
        return dqn(images, subgoals).argmax(-1)


def attention_saliency(dqn: NavQNetwork, branch: AttentionBranch, variant: str) -> SaliencyFn:
    explained = ExplainedQNetwork(dqn, branch, variant).eval()

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        with torch.no_grad():
            return explained(images, subgoals)[-1]

    return saliency


def visual_backprop_saliency(dqn: NavQNetwork) -> SaliencyFn:
    return VisualBackProp(dqn)


def grad_cam_saliency(dqn: NavQNetwork) -> SaliencyFn:
    """captum ``LayerGradCam`` on the last conv layer (the head's conv on the features), ReLU'd and
    bilinearly upsampled to the input size."""
    cam = LayerGradCam(dqn, dqn.head[0])

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        target = greedy_action(dqn, images, subgoals)
        maps = cam.attribute(images, target=target, additional_forward_args=(subgoals,), relu_attributions=True)
        return LayerAttribution.interpolate(maps.detach(), tuple(images.shape[-2:]), "bilinear")[:, 0]

    return saliency


def smoothgrad_saliency(dqn: NavQNetwork, samples: int, noise_std: float) -> SaliencyFn:
    """captum ``NoiseTunnel`` (smoothgrad) over ``Saliency``: mean absolute gradient over noisy
    copies, the max over channels per pixel. ``noise_std`` is in image units (inputs lie in [0, 1])."""
    tunnel = NoiseTunnel(Saliency(dqn))

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        target = greedy_action(dqn, images, subgoals)
        grads = tunnel.attribute(images, nt_type="smoothgrad", nt_samples=samples, stdevs=noise_std, target=target,
                                 additional_forward_args=(subgoals,), nt_samples_batch_size=samples)  # fmt: skip
        return grads.detach().abs().amax(dim=1)

    return saliency


def integrated_gradients_saliency(dqn: NavQNetwork, steps: int) -> SaliencyFn:
    """captum ``IntegratedGradients`` from the all-zero image; the absolute attribution summed over channels."""
    integrated = IntegratedGradients(dqn)

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        target = greedy_action(dqn, images, subgoals)
        attributions = integrated.attribute(images, baselines=torch.zeros_like(images), target=target, n_steps=steps,
                                            additional_forward_args=(subgoals,), internal_batch_size=256)  # fmt: skip
        return attributions.detach().abs().sum(dim=1)

    return saliency


def perturbation_saliency(dqn: NavQNetwork, sigma: float, stride: int, blur_sigma: float = 3.0) -> SaliencyFn:
    """Greydanus et al. (2018) on Q-values: blend a Gaussian patch (mask ``sigma`` px, theirs 5) of
    the image blurred with ``blur_sigma`` px (theirs 3) into the image at every ``stride``-th pixel,
    score ``0.5 * ||Q(I) - Q(I')||^2``, upsample."""

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        n, _, h, w = images.shape
        blurred = gaussian_blur(images, blur_sigma)
        ys, xs = torch.arange(0, h, stride), torch.arange(0, w, stride)
        grid_y, grid_x = torch.meshgrid(ys, xs, indexing="ij")
        rows, cols = torch.arange(h, dtype=images.dtype), torch.arange(w, dtype=images.dtype)
        masks = torch.exp(-((rows[None, :, None] - grid_y.reshape(-1, 1, 1)) ** 2
                            + (cols[None, None, :] - grid_x.reshape(-1, 1, 1)) ** 2) / (2 * sigma**2))  # fmt: skip
        scores = torch.empty(n, len(masks))
        with torch.no_grad():
            reference = dqn(images, subgoals)
            for i, image in enumerate(images):
                perturbed = image * (1 - masks[:, None]) + blurred[i] * masks[:, None]
                q = dqn(perturbed, subgoals[i].expand(len(masks), -1))
                scores[i] = 0.5 * (q - reference[i]).pow(2).sum(-1)
        coarse = scores.view(n, 1, len(ys), len(xs))
        return F.interpolate(coarse, size=(h, w), mode="bilinear", align_corners=False)[:, 0]

    return saliency


def edge_saliency(sigma: float = 1.0) -> SaliencyFn:
    """The input's Sobel gradient magnitude (``scipy.ndimage.sobel``) summed over channels, blurred by
    ``sigma`` px: where the image changes (class boundaries, object outlines), whatever the DQN does."""

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        x = images.detach().cpu().numpy()
        magnitude = np.hypot(sobel(x, axis=-1, mode="nearest"), sobel(x, axis=-2, mode="nearest")).sum(1)
        return gaussian_blur(torch.from_numpy(magnitude[:, None]).to(images), sigma)[:, 0]

    return saliency


def random_saliency(seed: int) -> SaliencyFn:
    """Uniform noise maps, reproducible: the ``k``-th call draws from a generator seeded ``seed + k``."""
    calls = itertools.count(seed)

    def saliency(images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
        generator = torch.Generator().manual_seed(next(calls))
        return torch.rand(images.shape[0], *images.shape[-2:], generator=generator)

    return saliency


def make_saliency(name: str, dqn: NavQNetwork, branch: AttentionBranch | None = None, *, seed: int = 0,
                  smoothgrad_samples: int = 16, smoothgrad_noise: float = 0.15, ig_steps: int = 32,
                  perturbation_sigma: float = 5.0, perturbation_stride: int = 4,
                  perturbation_blur_sigma: float = 3.0) -> SaliencyFn:  # fmt: skip
    """The saliency method ``name`` (one of :data:`METHODS`) for the frozen ``dqn`` (and ``branch``)."""
    if name not in METHODS:
        raise ValueError(f"saliency method must be one of {METHODS}, got {name!r}")
    if name in NEEDS_BRANCH and branch is None:
        raise ValueError(f"saliency method {name!r} needs an attention branch")
    dqn.eval()
    builders = {
        "attention": lambda: attention_saliency(dqn, branch, "mean"),
        "attention_action": lambda: attention_saliency(dqn, branch, "action"),
        "visual_backprop": lambda: visual_backprop_saliency(dqn),
        "grad_cam": lambda: grad_cam_saliency(dqn),
        "smoothgrad": lambda: smoothgrad_saliency(dqn, smoothgrad_samples, smoothgrad_noise),
        "integrated_gradients": lambda: integrated_gradients_saliency(dqn, ig_steps),
        "perturbation": lambda: perturbation_saliency(
            dqn, perturbation_sigma, perturbation_stride, perturbation_blur_sigma
        ),
        "edges": edge_saliency,
        "random": lambda: random_saliency(seed),
    }
    return builders[name]()
