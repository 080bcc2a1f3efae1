"""Every saliency method on a small navigation DQN: shapes, finiteness, what each one reads."""

from __future__ import annotations

import pytest
import torch

from abn_torchrl.explain.saliency import METHODS, gaussian_blur, make_saliency
from abn_torchrl.explain.sanity import with_random_trunk
from abn_torchrl.modules import AttentionBranch, ExplainedQNetwork, NavQNetwork


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    dqn = NavQNetwork(in_channels=3, channels=(8, 16, 16), hidden=32, image_size=32).eval()
    branch = AttentionBranch(dqn.feature_channels, hidden=(8,)).eval()
    images, subgoals = torch.rand(5, 3, 32, 32), torch.rand(5, 2)
    return dqn, branch, images, subgoals


@pytest.mark.parametrize("name", METHODS)
def test_every_method_returns_finite_maps_of_the_input_size(model, name):
    dqn, branch, images, subgoals = model
    method = make_saliency(name, dqn, branch, smoothgrad_samples=3, ig_steps=4, perturbation_stride=8)
    maps = method(images, subgoals)
    assert maps.shape == (5, 32, 32) and torch.isfinite(maps).all()
    assert not maps.requires_grad
    assert maps.flatten(1).std(1).gt(0).all(), "a map without any ranking of pixels"


def test_attention_is_the_explained_policys_map(model):
    dqn, branch, images, subgoals = model
    expected = ExplainedQNetwork(dqn, branch, "mean")(images, subgoals)[-1]
    assert torch.equal(make_saliency("attention", dqn, branch)(images, subgoals), expected)


def test_random_maps_are_seeded(model):
    dqn, _, images, subgoals = model
    a, b = make_saliency("random", dqn, seed=3), make_saliency("random", dqn, seed=3)
    first = a(images, subgoals)
    assert torch.equal(first, b(images, subgoals)) and not torch.equal(first, a(images, subgoals))


def test_gradient_methods_explain_the_greedy_action(model):
    dqn, _, images, subgoals = model
    image = images[:1].clone().requires_grad_(True)
    q = dqn(image, subgoals[:1])
    q[0, q.argmax()].backward()
    by_hand = image.grad.abs().amax(1)
    smooth = make_saliency("smoothgrad", dqn, smoothgrad_samples=1, smoothgrad_noise=1e-6)(images[:1], subgoals[:1])
    torch.testing.assert_close(smooth, by_hand, rtol=1e-3, atol=1e-6)


def grad_cam_by_hand(dqn, images, subgoals, action):
    """Grad-CAM written out: the head conv's output A, the gradient of Q[action] with respect to it,
    weights = spatial mean of the gradient, ReLU(sum_k w_k A_k), bilinear upsampling."""
    features = dqn.features(images.clone().requires_grad_(True), subgoals)  # the DQN's weights may be frozen
    activation = dqn.head[0](features)
    q = dqn.head[1:](activation)
    grads = torch.autograd.grad(q.gather(1, action[:, None]).sum(), activation)[0]
    cam = torch.relu((grads.mean(dim=(2, 3), keepdim=True) * activation).sum(1, keepdim=True))
    return torch.nn.functional.interpolate(cam.detach(), size=images.shape[-2:], mode="bilinear")[:, 0]


def test_grad_cam_explains_the_greedy_action(model):
    dqn, _, images, subgoals = model
    greedy = dqn(images, subgoals).argmax(-1)
    maps = make_saliency("grad_cam", dqn)(images, subgoals)
    torch.testing.assert_close(maps, grad_cam_by_hand(dqn, images, subgoals, greedy), rtol=1e-4, atol=1e-6)
    other = grad_cam_by_hand(dqn, images, subgoals, (greedy + 1) % 3)
    assert not torch.allclose(maps, other, rtol=1e-3, atol=1e-6)


def test_integrated_gradients_explain_the_greedy_action(model):
    from captum.attr import IntegratedGradients

    dqn, _, images, subgoals = model
    greedy = dqn(images, subgoals).argmax(-1)
    maps = make_saliency("integrated_gradients", dqn, ig_steps=8)(images, subgoals)

    def by_target(target):
        attributions = IntegratedGradients(dqn).attribute(images, baselines=torch.zeros_like(images), target=target,
                                                           n_steps=8, additional_forward_args=(subgoals,))  # fmt: skip
        return attributions.detach().abs().sum(1)

    torch.testing.assert_close(maps, by_target(greedy), rtol=1e-4, atol=1e-7)
    for shift in (1, 2):
        assert not torch.allclose(maps, by_target((greedy + shift) % 3), rtol=1e-3, atol=1e-7)


def test_perturbation_blurs_the_image_with_its_own_sigma(model):
    """Greydanus et al.: a mask of sigma 5 blends in the image blurred with sigma 3; a constant
    image is unchanged by any blur, so its map is zero, and the blur sigma changes the map."""
    dqn, _, images, subgoals = model
    flat = torch.full_like(images[:2], 0.4)
    assert make_saliency("perturbation", dqn, perturbation_stride=8)(flat, subgoals[:2]).abs().max() < 1e-10
    a = make_saliency("perturbation", dqn, perturbation_stride=8, perturbation_blur_sigma=3.0)(images, subgoals)
    b = make_saliency("perturbation", dqn, perturbation_stride=8, perturbation_blur_sigma=1.0)(images, subgoals)
    assert not torch.allclose(a, b)


def test_blur_keeps_constant_images_and_smooths_edges():
    flat = torch.full((1, 2, 9, 9), 0.7)
    assert torch.allclose(gaussian_blur(flat, 2.0), flat)
    edge = torch.zeros(1, 1, 9, 9)
    edge[..., 4:] = 1
    blurred = gaussian_blur(edge, 1.5)
    assert 0 < blurred[0, 0, 4, 3] < 1 and blurred.shape == edge.shape
    tiny = torch.rand(1, 2, 3, 5)  # smaller than the kernel (radius 15 for sigma 5): the kernel is cut
    small = gaussian_blur(tiny, 5.0)
    assert small.shape == tiny.shape and torch.isfinite(small).all()
    torch.testing.assert_close(small.mean(), tiny.mean(), rtol=0.2, atol=0)
    pixel = torch.rand(1, 1, 1, 1)
    assert torch.equal(gaussian_blur(pixel, 5.0), pixel)


def test_blur_kernel_reaches_ceil_3_sigma_and_mirrors_at_the_border():
    """Sigma 1.5 reaches 5 pixels; the border is mirrored without repeating the edge pixel (torch's
    ``reflect``), so an impulse on the edge spreads as the half kernel."""
    x = torch.arange(-5, 6, dtype=torch.float32)
    kernel = torch.exp(-0.5 * (x / 1.5) ** 2)
    kernel /= kernel.sum()
    impulses = torch.zeros(2, 1, 21, 21)
    impulses[0, 0, 10, 10] = impulses[1, 0, 10, 0] = 1
    centre, edge = gaussian_blur(impulses, 1.5)[:, 0]
    torch.testing.assert_close(centre[5:16, 5:16], torch.outer(kernel, kernel))
    assert centre.sum(0).count_nonzero() == centre.sum(1).count_nonzero() == 11  # nothing beyond 5 pixels
    torch.testing.assert_close(edge[10, :6], kernel[5] * kernel[5:])


def test_unknown_methods_and_missing_branch_are_clear_errors(model):
    dqn = model[0]
    with pytest.raises(ValueError, match="must be one of"):
        make_saliency("lime", dqn)
    with pytest.raises(ValueError, match="needs an attention branch"):
        make_saliency("attention", dqn)


def test_edges_mark_an_outline_and_ignore_the_dqn(model):
    dqn, _, _, subgoals = model
    images = torch.zeros(5, 3, 32, 32)
    images[:, 0, 10:20, 10:20] = 1.0
    maps = make_saliency("edges", dqn)(images, subgoals)
    assert (maps[:, 15, 10] > 10 * maps[:, 15, 15].clamp_min(1e-6)).all()  # on the outline, not inside
    assert maps[:, 2, 2].max() < 1e-6  # nothing where the image is flat
    torch.testing.assert_close(maps, make_saliency("edges", with_random_trunk(dqn, 0))(images, subgoals))
