"""Deletion / insertion on a toy model whose decision depends only on a known image region."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from abn_torchrl.explain.metrics import auc, causal_curve

SIZE, REGION = 16, (slice(2, 6), slice(9, 13))  # a 4 x 4 patch: 16 of 256 pixels


def region_score(images: torch.Tensor) -> torch.Tensor:
    """The toy model's confidence: the mean of the region, in [0, 1]; nothing else matters."""
    return images[:, :, REGION[0], REGION[1]].mean(dim=(1, 2, 3))


@pytest.fixture
def toy():
    generator = torch.Generator().manual_seed(0)
    images = torch.rand(8, 2, SIZE, SIZE, generator=generator)
    images[:, :, REGION[0], REGION[1]] = 1.0
    oracle = torch.zeros(8, SIZE, SIZE)
    oracle[:, REGION[0], REGION[1]] = 1.0
    oracle += 1e-3 * torch.rand(8, SIZE, SIZE, generator=generator)  # an order inside and outside the region
    noise = torch.rand(8, SIZE, SIZE, generator=generator)
    return images, oracle, noise


def test_oracle_beats_random_and_inverted_oracle_loses(toy):
    images, oracle, noise = toy
    deletion = {name: auc(causal_curve(region_score, images, m, "deletion", 4)).mean()
                for name, m in [("oracle", oracle), ("random", noise), ("inverted", -oracle)]}  # fmt: skip
    insertion = {name: auc(causal_curve(region_score, images, m, "insertion", 4)).mean()
                 for name, m in [("oracle", oracle), ("random", noise), ("inverted", -oracle)]}  # fmt: skip
    assert deletion["oracle"] < 0.05 < deletion["random"] < deletion["inverted"]
    assert insertion["oracle"] > 0.9 and insertion["oracle"] > insertion["random"] > insertion["inverted"]
    assert deletion["random"] == pytest.approx(0.5, abs=0.1)


def test_curve_has_both_end_points_and_one_point_per_step(toy):
    images, oracle, _ = toy
    substrate = torch.full_like(images, 0.25)
    for step, n_steps in [(1, 256), (16, 16), (100, 3)]:
        curves = causal_curve(region_score, images, oracle, "deletion", step, substrate=substrate)
        assert curves.shape == (8, n_steps + 1)
        assert torch.allclose(curves[:, 0], region_score(images))
        assert torch.allclose(curves[:, -1], torch.full((8,), 0.25))
    curves = causal_curve(region_score, images, oracle, "insertion", 16, substrate=substrate)
    assert torch.allclose(curves[:, 0], torch.full((8,), 0.25)) and torch.allclose(curves[:, -1], torch.ones(8))
    assert torch.allclose(curves[:, 1], torch.ones(8))  # the whole region is in after one step of 16 pixels


def test_deletion_defaults_to_zeros_and_insertion_to_a_blurred_image(toy):
    images, oracle, _ = toy
    deletion = causal_curve(region_score, images, oracle, "deletion", 64)
    insertion = causal_curve(region_score, images, oracle, "insertion", 64)
    assert torch.all(deletion[:, -1] == 0)
    assert torch.all((insertion[:, 0] > 0.3) & (insertion[:, 0] < 1.0))  # the region blurred into its surround


def test_several_scores_at_once_give_one_curve_each(toy):
    images, oracle, _ = toy
    curves = causal_curve(lambda x: torch.stack([region_score(x), 1 - region_score(x)], -1), images, oracle,
                          "deletion", 32)  # fmt: skip
    assert curves.shape == (8, 9, 2)
    assert torch.allclose(auc(curves)[:, 0] + auc(curves)[:, 1], torch.ones(8))


def deletion_order(saliency: torch.Tensor, **kwargs) -> torch.Tensor:
    """The step at which each pixel of a (1, H, W) map is deleted (step 1: one pixel per step)."""
    h, w = saliency.shape[-2:]
    images = torch.ones(1, 1, h, w)
    curves = causal_curve(lambda x: x.reshape(len(x), -1), images, saliency, "deletion", 1, **kwargs)
    return (curves[0] == 0).float().argmax(0)  # (H * W,) the first step at which the pixel is zero


def test_ties_are_broken_in_a_seeded_random_order_not_by_raster_position():
    flat = torch.zeros(1, 8, 8)
    order = deletion_order(flat)
    assert sorted(order.tolist()) == list(range(1, 65))  # one pixel per step
    assert not torch.equal(order, torch.arange(1, 65))  # not the top rows first
    assert order[:8].float().mean() > 8  # the top row is spread over the steps
    assert torch.equal(order, deletion_order(flat, seed=0)) and torch.equal(order, deletion_order(flat))
    assert not torch.equal(order, deletion_order(flat, seed=1))
    ranked = torch.zeros(1, 8, 8)
    ranked[0, 7, 7] = 1.0  # a salient pixel still goes first, whatever the seed
    assert deletion_order(ranked, seed=3)[63] == 1


def test_numpy_integer_steps_are_accepted_and_bools_refused(toy):
    images, oracle, _ = toy
    expected = causal_curve(region_score, images, oracle, "deletion", 16)
    assert torch.equal(causal_curve(region_score, images, oracle, "deletion", np.int64(16)), expected)
    with pytest.raises(ValueError, match="step must be a positive"):
        causal_curve(region_score, images, oracle, "deletion", True)
    with pytest.raises(ValueError, match="step must be a positive"):
        causal_curve(region_score, images, oracle, "deletion", 16.0)


def test_insertion_works_on_images_smaller_than_the_blur_kernel():
    images = torch.rand(2, 3, 6, 6)
    curves = causal_curve(lambda x: x.mean(dim=(1, 2, 3)), images, torch.rand(2, 6, 6), "insertion", 4)
    assert curves.shape == (2, 10) and torch.isfinite(curves).all()
    torch.testing.assert_close(curves[:, -1], images.mean(dim=(1, 2, 3)))


def test_auc_of_a_constant_curve_is_that_constant():
    for value in (0.0, 0.3, 1.0):
        assert torch.allclose(auc(torch.full((5, 17), value)), torch.full((5,), value))
    assert auc(torch.tensor([[0.0, 1.0]])).item() == pytest.approx(0.5)


BAD = [
    (torch.zeros(8, SIZE, SIZE + 1), "deletion", 4, "saliency must be"),
    (torch.full((8, SIZE, SIZE), float("nan")), "deletion", 4, "NaN"),
    (torch.zeros(8, SIZE, SIZE), "deletion", 0, "step must be a positive"),
    (torch.zeros(8, SIZE, SIZE), "deletion", -3, "step must be a positive"),
    (torch.zeros(8, SIZE, SIZE), "removal", 4, "mode must be one of"),
]


@pytest.mark.parametrize(("saliency", "mode", "step", "message"), BAD, ids=["size", "nan", "step0", "step<0", "mode"])
def test_bad_input_is_a_clear_error(toy, saliency, mode, step, message):
    images = toy[0]
    with pytest.raises(ValueError, match=message):
        causal_curve(region_score, images, saliency, mode, step)
    with pytest.raises(ValueError, match="curves must be"):
        auc(torch.zeros(4, 1))
