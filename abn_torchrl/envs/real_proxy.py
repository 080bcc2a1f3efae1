"""The real-proxy env: an agent's env in the held-out ``real`` look, with semantics from a SegNet."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import torch
from omegaconf import DictConfig
from torchrl.envs import Compose, TransformedEnv

from abn_torchrl.config import ConfigError
from abn_torchrl.envs.factory import make_env, split_env_config
from abn_torchrl.envs.home_nav import HomeNavEnv
from abn_torchrl.transforms import SegmentationToImage, SegNetSegmentation, SelectInput, SubgoalEncoding


def make_real_proxy_env(
    cfg: Mapping[str, Any] | DictConfig, segnet: torch.nn.Module | None = None, seed: int | None = None
) -> TransformedEnv:
    """:func:`~abn_torchrl.envs.make_env` for the real proxy: ``cfg`` must name a held-out appearance.

    RGB and depth are the appearance's noisy camera and depth sensor. Wherever ``semantic`` would
    be rendered, the env renders RGB instead and ``segnet`` turns it into ``semantic``
    (:class:`~abn_torchrl.transforms.SegNetSegmentation`), so the simulator's labels never reach
    the agent; the network sees the same keys, dtypes and specs as in simulation.
    """
    config, transform = split_env_config(cfg)
    if config.appearance == "sim":
        raise ConfigError("real_proxy.env.appearance must be a held-out appearance, not 'sim'")
    if "semantic" not in config.sensors:
        return make_env(cfg, seed=seed)
    if segnet is None:
        raise ConfigError("real_proxy.segnet: a semantic agent in the real proxy needs a SegNet checkpoint")
    sensors = tuple(dict.fromkeys("rgb" if name == "semantic" else name for name in config.sensors))
    options = {f.name: getattr(config, f.name) for f in dataclasses.fields(config)} | {"sensors": sensors}
    env = HomeNavEnv(seed=seed, **options)
    steps = [
        SegNetSegmentation(segnet),
        SegmentationToImage(transform.get("semantic_encoding", "onehot")),
        SubgoalEncoding(transform.get("subgoal_max_distance", 2.0)),
        SelectInput(transform["input"], max_depth=transform.get("max_depth", 5.0)),
    ]
    return TransformedEnv(env, Compose(*steps))
