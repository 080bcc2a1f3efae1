"""Tests of the SegNet: shapes, pooling-index unpooling, prediction format."""

from __future__ import annotations

import pytest
import torch

from abn_torchrl.modules import SegNet


def test_scores_have_one_map_per_class_at_the_input_size():
    net = SegNet(n_classes=3, channels=(8, 16, 16))
    assert net(torch.rand(2, 3, 32, 48)).shape == (2, 3, 32, 48)


def test_the_decoder_unpools_with_the_encoder_pooling_indices_in_reverse_order():
    net = SegNet(channels=(4, 8, 8)).eval()
    pooled, unpooled = [], []
    net.pool.register_forward_hook(lambda module, args, out: pooled.append(out[1]))
    net.unpool.register_forward_hook(lambda module, args, out: unpooled.append((args[1], out)))
    net(torch.rand(1, 3, 32, 32))
    assert len(pooled) == len(unpooled) == 3
    for indices, (used, out) in zip(reversed(pooled), unpooled, strict=True):
        assert used is indices
        # a sparse map: one value per 2x2 window, at the position the maximum came from
        flat = out.flatten(2)
        assert (flat != 0).sum() <= indices.numel()
        positions = torch.zeros_like(flat, dtype=torch.bool).scatter_(2, indices.flatten(2), True)
        assert not flat[~positions].any()


def test_a_side_that_does_not_divide_by_the_pooling_is_refused():
    with pytest.raises(ValueError, match="divisible by 8"):
        SegNet(channels=(4, 8, 8))(torch.rand(1, 3, 36, 32))


def test_predict_gives_class_ids_in_the_simulators_semantic_format():
    net = SegNet(channels=(4, 8)).eval()
    rgb = torch.randint(0, 256, (2, 5, 16, 16, 3), dtype=torch.uint8)
    ids = net.predict(rgb)
    assert ids.shape == (2, 5, 16, 16) and ids.dtype == torch.uint8
    assert set(ids.unique().tolist()) <= {0, 1, 2}
    scores = net(rgb.reshape(-1, 16, 16, 3).movedim(-1, 1).float() / 255)
    assert torch.equal(ids.reshape(-1, 16, 16), scores.argmax(1).to(torch.uint8))
