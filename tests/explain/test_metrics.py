"""Deletion / insertion on a toy model whose decision depends only on a known image region."""

from __future__ import annotations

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
