"""Tests of SegNetSegmentation and the real-proxy env: specs, formats, and real-proxy sensors."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torchrl.envs import Compose, TransformedEnv
from torchrl.envs.utils import check_env_specs

from abn_torchrl.config import ConfigError
from abn_torchrl.envs import HomeNavEnv, make_env
from abn_torchrl.envs.evaluation import base_env
from abn_torchrl.envs.real_proxy import make_real_proxy_env
from abn_torchrl.modules import SegNet
from abn_torchrl.scene.appearance import REAL, apply_depth_noise
from abn_torchrl.transforms import SegmentationToImage, SegNetSegmentation, SelectInput

SIZE = 16
ENV = {"layout": ["living_room"], "image_size": SIZE, "max_steps": 10, "planner_min_iterations": 200}
REAL_PROXY = {"appearance": "real", "jitter_m": 0.1, "jitter_deg": 5.0}


@pytest.fixture(scope="module")
def segnet():
    torch.manual_seed(0)
    return SegNet(channels=(4, 8)).eval()


def test_segnet_semantic_has_the_simulators_spec_and_passes_check_env_specs(segnet):
    sim = HomeNavEnv(sensors=("semantic",), **ENV)
    env = TransformedEnv(
        HomeNavEnv(sensors=("rgb",), appearance="real", **ENV),
        Compose(SegNetSegmentation(segnet), SegmentationToImage(), SelectInput("semantic")),
    )
    check_env_specs(env, seed=0)
    assert env.observation_spec["semantic"] == sim.observation_spec["semantic"]
    td = env.reset()
    assert td["semantic"].dtype == torch.uint8 and td["semantic"].shape == (SIZE, SIZE)
    assert torch.equal(td["semantic"], segnet.predict(td["rgb"]))
    assert td["image"].shape == (3, SIZE, SIZE)
    env.close()
    sim.close()


def test_the_transform_needs_the_camera_image(segnet):
    env = TransformedEnv(HomeNavEnv(sensors=("depth",), **ENV), SegNetSegmentation(segnet))
    with pytest.raises(KeyError, match="rgb"):
        env.transform.transform_observation_spec(env.base_env.observation_spec.clone())


def test_a_semantic_agent_in_the_real_proxy_reads_segnet_output_never_the_simulators_labels(segnet):
    cfg = ENV | REAL_PROXY | {"input": "semantic"}
    env = make_real_proxy_env(cfg, segnet, seed=0)
    assert base_env(env).config.sensors == ("rgb",)  # no ground truth is rendered at all
    assert base_env(env).config.appearance == "real"
    check_env_specs(env, seed=0)
    sim = make_env(ENV | {"input": "semantic"})
    for key in ("image", "subgoal_features", "semantic"):
        assert env.observation_spec[key] == sim.observation_spec[key], key
    rollout = env.rollout(5)
    assert torch.equal(rollout["semantic"], segnet.predict(rollout["rgb"]))
    env.close()
    sim.close()


def test_rgb_and_depth_agents_get_the_real_looks_noisy_sensors():
    for input_type in ("rgb", "depth"):
        env = make_real_proxy_env(ENV | REAL_PROXY | {"input": input_type}, seed=0)
        nav = base_env(env)
        assert nav.config.sensors == (input_type,) and nav.renderer.appearance is REAL
        env.close()


def test_the_real_proxy_shifts_the_layout_slightly():
    env = make_real_proxy_env(ENV | REAL_PROXY | {"input": "depth"}, seed=0)
    env.reset()
    fixed = {(i.kind, i.position) for i in base_env(env).layouts[0].furniture}
    shifted = base_env(env).episode.world.layout.furniture
    moved = [np.hypot(*np.subtract(item.position, original.position))
             for item, original in zip(shifted, base_env(env).layouts[0].furniture, strict=True)]  # fmt: skip
    assert {(i.kind, i.position) for i in shifted} != fixed
    assert max(moved) <= 0.1 * np.sqrt(2) + 1e-9
    env.close()


def test_wrong_real_proxy_configs_are_refused():
    with pytest.raises(ConfigError, match="appearance"):
        make_real_proxy_env(ENV | {"input": "depth", "appearance": "sim"})
    with pytest.raises(ConfigError, match="real_proxy.segnet"):
        make_real_proxy_env(ENV | REAL_PROXY | {"input": "semantic"})


def test_depth_sensor_model_noise_grows_with_distance_and_drops_edges_and_far_pixels():
    noise = REAL.depth_noise
    rng = np.random.default_rng(0)
    near, far = np.full((64, 64), 1.0), np.full((64, 64), 4.0)
    assert np.std(apply_depth_noise(far, noise, rng) - far) > 8 * np.std(apply_depth_noise(near, noise, rng) - near)
    beyond = np.full((8, 8), noise.max_range_m + 0.5)
    assert (apply_depth_noise(beyond, noise, rng) == 0).all()
    step = np.ones((32, 32))
    step[:, 16:] = 3.0  # an object edge: a 2 m depth jump between columns 15 and 16
    dropped = apply_depth_noise(step, noise, rng) == 0
    assert dropped[:, 16].mean() > 0.4 and not dropped[:, :16].any() and not dropped[:, 17:].any()
