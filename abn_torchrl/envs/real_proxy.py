"""The real-proxy env: an agent's env in the held-out ``real`` look, with semantics from a SegNet."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import torch
from omegaconf import DictConfig
from torchrl.envs import TransformedEnv

from abn_torchrl.config import ConfigError
from abn_torchrl.envs.factory import make_env, split_env_config


def require_held_out_look(appearance: str) -> None:
    """The real proxy's ``real_proxy.env.appearance`` must be a look the agents never trained in."""
    if appearance == "sim":
        raise ConfigError("real_proxy.env.appearance must be a held-out appearance, not 'sim'")


def make_real_proxy_env(
    cfg: Mapping[str, Any] | DictConfig, segnet: torch.nn.Module | None = None, seed: int | None = None
) -> TransformedEnv:
    """:func:`~abn_torchrl.envs.make_env` for the real proxy: ``cfg`` must name a held-out appearance.

    RGB and depth are the appearance's noisy camera and depth sensor; a semantic agent reads the
    ``segnet``'s segmentation of the camera image, never the simulator's labels.
    """
    config, _ = split_env_config(cfg)
    require_held_out_look(config.appearance)
    if "semantic" not in config.sensors:
        return make_env(cfg, seed=seed)
    if segnet is None:
        raise ConfigError("real_proxy.segnet: a semantic agent in the real proxy needs a SegNet checkpoint")
    return make_env(cfg, seed=seed, segnet=segnet)
