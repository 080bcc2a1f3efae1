"""The pipeline's config is checked as a whole before its first stage."""

from __future__ import annotations

import pytest

from abn_torchrl.app import check_config
from abn_torchrl.config import ConfigError
from abn_torchrl.pipeline import validate


@pytest.mark.parametrize("preset", ["quick", "paper", "clutter", "memory_margin"])
def test_presets_are_valid(compose_config, preset):
    check_config(compose_config("pipeline", [f"preset={preset}"]), validate)


@pytest.mark.parametrize(("override", "key"), [
    ("explain.step=0", "explain.step"), ("distill.lr=-1", "distill.lr"), ("tour.seeds=[]", "tour.seeds"),
    ("evaluate.seed=0", r"evaluate\.seed: episode seeds \[0, "),
    ("evaluate.seed=4000000", "the views of the run's SegNet"),
    ("real_proxy.segnet=checkpoints/segnet.pt", "the views of real_proxy"),
    ("real_proxy.env.appearance=sim", "real_proxy.env.appearance"),
])  # fmt: skip
def test_a_bad_value_of_any_stage_fails_before_the_first(compose_config, override, key):
    segnet_case = [override, "evaluate.seed=4000100", "env.camera_fov_deg=120"]  # the committed SegNet's camera
    overrides = segnet_case if override.startswith("real_proxy.segnet") else [override]
    with pytest.raises(ConfigError, match=key):
        check_config(compose_config("pipeline", overrides), validate)


def test_the_runs_segnet_must_train_on_the_agents_image_size(compose_config):
    agent = ["dqn_checkpoint=checkpoints/dqn_semantic.pt"]  # reads 64 px images
    check_config(compose_config("pipeline", agent), validate)
    with pytest.raises(ConfigError, match="the run's SegNet will train on 32 px images; dqn_checkpoint reads 64 px"):
        check_config(compose_config("pipeline", [*agent, "env.image_size=32"]), validate)
