"""Tests of the SegNet training: labelled real-proxy views, augmentation, learning, the app and its config checks."""

from __future__ import annotations

import json

import pytest
import torch
from omegaconf import OmegaConf

from abn_torchrl.agents import load_segnet
from abn_torchrl.app import check_config
from abn_torchrl.config import ConfigError
from abn_torchrl.modules import SegNet
from abn_torchrl.train_segnet import (
    SegNetJob,
    augment,
    confusion,
    iou_metrics,
    render_views,
    run,
    score,
    train_segnet,
)
from abn_torchrl.train_segnet import validate as validate_segnet

SMALL = {"layout": ["living_room"], "image_size": 32, "planner_min_iterations": 200, "appearance": "real"}
TINY_APP = ["env.layout=[living_room]", "env.image_size=16", "env.planner_min_iterations=200",
            "segnet.channels=[4,8]", "segnet.train_images=12", "segnet.val_images=6", "segnet.epochs=1",
            "segnet.grid_images=2"]  # fmt: skip


@pytest.fixture(scope="module")
def views():
    return render_views(SMALL, 32, seed=4_000_000, frame_stride=2, yaw_jitter_deg=20.0)


def test_views_are_labelled_real_proxy_images_reproducible_per_seed(views):
    rgb, labels = views
    assert rgb.shape == (32, 32, 32, 3) and rgb.dtype == torch.uint8
    assert labels.shape == (32, 32, 32) and set(labels.unique().tolist()) == {0, 1, 2}
    again = render_views(SMALL, 4, seed=4_000_000, frame_stride=2, yaw_jitter_deg=20.0)
    assert torch.equal(again[0], rgb[:4]) and torch.equal(again[1], labels[:4])
    sim = render_views(SMALL | {"appearance": "sim"}, 4, seed=4_000_000, frame_stride=2, yaw_jitter_deg=20.0)
    assert torch.equal(sim[1], labels[:4])  # the same poses in the sim look: same labels, other pixels
    assert (sim[0].float() - rgb[:4].float()).abs().mean() > 10


def test_augmentations_keep_image_and_labels_aligned(views):
    rgb, labels = views
    images = rgb[:8].movedim(-1, 1).float() / 255
    aug = OmegaConf.create({"flip": 1.0, "crop": 0.0, "crop_min_scale": 1.0, "contrast": 0.0,
                            "contrast_range": [1.0, 1.0], "noise": 0.0, "noise_std": 0.0})  # fmt: skip
    flipped, flipped_labels = augment(images, labels[:8].long(), aug, torch.Generator().manual_seed(0))
    assert torch.allclose(flipped, images.flip(-1), atol=1e-6) and torch.equal(
        flipped_labels, labels[:8].long().flip(-1)
    )
    full = OmegaConf.create({"flip": 0.5, "crop": 1.0, "crop_min_scale": 0.5, "contrast": 1.0,
                             "contrast_range": [0.5, 1.5], "noise": 1.0, "noise_std": 0.1})  # fmt: skip
    out, out_labels = augment(images, labels[:8].long(), full, torch.Generator().manual_seed(0))
    assert out.shape == images.shape and out.min() >= 0 and out.max() <= 1 and not torch.equal(out, images)
    assert out_labels.shape == labels[:8].shape and set(out_labels.unique().tolist()) <= {0, 1, 2}


def test_iou_of_a_known_confusion():
    target = torch.tensor([0, 0, 1, 1, 2, 2])
    predicted = torch.tensor([0, 1, 1, 1, 2, 0])
    metrics = iou_metrics(confusion(predicted, target, 3))
    assert metrics["iou"] == pytest.approx({"floor": 1 / 3, "wall": 2 / 3, "furniture": 1 / 2})
    assert metrics["miou"] == pytest.approx((1 / 3 + 2 / 3 + 1 / 2) / 3)
    assert metrics["pixel_accuracy"] == pytest.approx(4 / 6)


def test_a_short_training_raises_miou_on_a_small_set(views):
    torch.manual_seed(0)
    net = SegNet(channels=(8, 16))
    rgb, labels = views
    before = score(net, rgb, labels)["miou"]
    s = OmegaConf.create({"epochs": 25, "batch_size": 8, "lr": 3e-3, "weight_decay": 0.0, "augment": {
        "flip": 0.5, "crop": 0.3, "crop_min_scale": 0.8, "contrast": 0.3, "contrast_range": [0.8, 1.2],
        "noise": 0.3, "noise_std": 0.03}})  # fmt: skip
    history = train_segnet(net, rgb, labels, s, seed=0)
    after = score(net, rgb, labels)["miou"]
    assert history[-1]["loss"] < history[0]["loss"]
    assert after > before + 0.4 and after > 0.75, (before, after)


def test_a_run_writes_checkpoint_metrics_and_the_prediction_grid(compose_config, tmp_path):
    cfg = compose_config("train_segnet", TINY_APP)
    check_config(cfg, validate_segnet)
    run(SegNetJob.from_config(cfg), tmp_path)
    metrics = json.loads((tmp_path / "segnet.json").read_text())
    for key in ("real_heldout", "sim"):
        assert set(metrics[key]["iou"]) == {"floor", "wall", "furniture"} and 0 <= metrics[key]["miou"] <= 1
    assert metrics["images"] == {"train": 12, "held_out": 6, "image_size": 16}
    net, size = load_segnet(tmp_path / "checkpoints" / "segnet.pt")
    assert size == 16 and net.channels == (4, 8) and not net.training
    assert (tmp_path / "segnet_predictions.png").stat().st_size > 0


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("segnet.augment.flip=1.5", "segnet.augment.flip"),
        ("segnet.lr=-1", "segnet.lr must be positive"),
        ("segnet.epochs=0", "segnet.epochs"),
        ("segnet.channels=[4,4,4,4,4,4,4]", "env.image_size"),
        ("segnet.val_seed=4000100", "overlap"),
        ("segnet.train_seed=2000000", "segnet.train_seed"),
        ("real_proxy.env.appearance=sim", "real_proxy.env.appearance"),
        ("segnet.augment.contrast_range=[1.5,0.5]", "segnet.augment.contrast_range"),
    ],
)
def test_bad_config_values_are_refused_naming_the_key(compose_config, override, message):
    with pytest.raises(ConfigError, match=message.replace(".", r"\.").replace("[", r"\[")):
        check_config(compose_config("train_segnet", [override]), validate_segnet)
