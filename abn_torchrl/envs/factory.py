"""Build the transformed env from the Hydra ``env`` config, in this process or in a collector worker."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import torch
from omegaconf import DictConfig, OmegaConf
from torchrl.envs import Compose, TransformedEnv

from abn_torchrl.config import ConfigError
from abn_torchrl.envs.core import HomeNavConfig
from abn_torchrl.envs.home_nav import HomeNavEnv
from abn_torchrl.scene.homes import load_homes
from abn_torchrl.scene.layout import LayoutError
from abn_torchrl.transforms import (
    INPUT_TYPES,
    FrameStack,
    PreviousAction,
    SegmentationToImage,
    SegNetSegmentation,
    SelectInput,
    StallMeter,
    SubgoalEncoding,
)

TRANSFORM_KEYS = ("input", "semantic_encoding", "subgoal_max_distance", "max_depth", "extra_sensors", "previous_action",
                  "frame_stack", "stall_meter")  # fmt: skip


def split_env_config(cfg: Mapping[str, Any] | DictConfig) -> tuple[HomeNavConfig, dict[str, Any]]:
    """Validate an ``env`` config: the :class:`HomeNavConfig` and the transform options.

    Raises :class:`ConfigError` naming the bad ``env.*`` key.
    """
    options = OmegaConf.to_container(cfg, resolve=True) if isinstance(cfg, DictConfig) else dict(cfg)
    transform = {key: options.pop(key) for key in TRANSFORM_KEYS if key in options}
    input_type = transform.setdefault("input", "semantic")
    if input_type not in INPUT_TYPES:
        raise ConfigError(f"env.input: unknown input type {input_type!r}; choose one of {list(INPUT_TYPES)}")
    extra = list(transform.pop("extra_sensors", None) or [])
    options["sensors"] = tuple(dict.fromkeys([*([] if input_type == "blind" else [input_type]), *extra]))
    try:
        config = HomeNavConfig(**options)
    except TypeError as err:
        raise ConfigError(f"env: {err}") from None
    except ValueError as err:  # the message starts with the key
        raise ConfigError(f"env.{err}") from None
    for name in config.layout:
        try:
            load_homes(name)
        except LayoutError as err:
            raise ConfigError(f"env.layout: {err}") from None
    previous = transform.get("previous_action", False)
    if not isinstance(previous, int) or previous < 0:
        raise ConfigError(f"env.previous_action must be false, true or a number of past actions, got {previous!r}")
    stall = transform.get("stall_meter", 0)
    if isinstance(stall, bool) or not isinstance(stall, int) or stall < 0:
        raise ConfigError(f"env.stall_meter must be a number of steps >= 0 (0: off), got {stall!r}")
    stack = transform.get("frame_stack", 1)
    if isinstance(stack, bool) or not isinstance(stack, int) or stack < 1:
        raise ConfigError(f"env.frame_stack must be a number of frames >= 1 (1: one frame, no stack), got {stack!r}")
    for key in ("subgoal_max_distance", "max_depth"):
        if key in transform and not transform[key] > 0:
            raise ConfigError(f"env.{key} must be positive, got {transform[key]!r}")
    return config, transform


def action_history(transform: Mapping[str, Any]) -> int:
    """How many past actions join the sub-goal vector, from the ``env.previous_action`` option (true: 1)."""
    return int(transform.get("previous_action", False))


def subgoal_scalars(config: HomeNavConfig, transform: Mapping[str, Any]) -> int:
    """Length of the network's sub-goal vector: angle and distance of the current and the looked-ahead sub-goals,
    the past actions' one-hots, the stall meter, the obstacle scan."""
    stall = bool(transform.get("stall_meter", 0))
    return 2 * (1 + config.subgoal_lookahead) + 3 * action_history(transform) + stall + config.obstacle_memory


def frame_stack(transform: Mapping[str, Any]) -> int:
    """How many frames the network image stacks, from the ``env.frame_stack`` option (1: the current one)."""
    return int(transform.get("frame_stack", 1))


def make_env(
    cfg: Mapping[str, Any] | DictConfig, seed: int | None = None, segnet: torch.nn.Module | None = None
) -> TransformedEnv:
    """The env for the configured input type, with its segmentation, sub-goal and input transforms.

    The result has ``"image"`` (float32, C x H x W; with ``env.frame_stack`` K > 1, the last K frames,
    K * C channels, the single newest one also in ``"frame"``) and ``"subgoal_features"`` for the network.
    Given a ``segnet``, the env renders RGB wherever ``semantic`` would be rendered and the SegNet
    makes ``semantic`` from it (:class:`~abn_torchrl.transforms.SegNetSegmentation`), so the
    simulator's labels never reach the agent; keys, dtypes and specs stay the same.
    """
    config, transform = split_env_config(cfg)
    options = {f.name: getattr(config, f.name) for f in dataclasses.fields(config)}
    steps = []
    if "semantic" in config.sensors:
        if segnet is not None:
            options["sensors"] = tuple(dict.fromkeys("rgb" if name == "semantic" else name for name in config.sensors))
            steps.append(SegNetSegmentation(segnet))
        steps.append(SegmentationToImage(transform.get("semantic_encoding", "onehot")))
    history = action_history(transform)
    if history:
        steps.append(PreviousAction(out_key="previous_action", history=history))
    stall_window = transform.get("stall_meter", 0)
    if stall_window:
        steps.append(StallMeter(stall_window, out_key="stall"))
    appended = ["previous_action"] * bool(history) + ["stall"] * bool(stall_window)
    appended += ["obstacle_scan"] * bool(config.obstacle_memory)
    pairs = ["subgoal_ahead"] * bool(config.subgoal_lookahead)
    steps.append(SubgoalEncoding(transform.get("subgoal_max_distance", 2.0), pair_keys=pairs, append_keys=appended))
    max_depth = transform.get("max_depth", 5.0)
    frames = frame_stack(transform)
    image_key = "frame" if frames > 1 else "image"
    steps.append(SelectInput(transform["input"], max_depth=max_depth, out_key=image_key, image_size=config.image_size))
    if frames > 1:
        steps.append(FrameStack(frames, in_key=image_key, out_key="image"))
    return TransformedEnv(HomeNavEnv(seed=seed, **options), Compose(*steps))
