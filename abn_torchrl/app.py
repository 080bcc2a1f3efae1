"""The shared frame of the Hydra entry points: validate first, then work in the run folder."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from abn_torchrl.checkpoint import CheckpointError
from abn_torchrl.collectors import CollectorError
from abn_torchrl.config import ConfigError
from abn_torchrl.schemas import GROUP_SCHEMAS, checked


def check_config(cfg: DictConfig, validate: Callable[[DictConfig], None]) -> None:
    """Every config group the app composes against its schema (``abn_torchrl.schemas``; a preset's keys of a
    group the app does not use are not its config), then the app's ``validate`` for what needs its own keys,
    more than one group or a checkpoint; a :class:`ConfigError` names the key."""
    for group, schema in GROUP_SCHEMAS.items():
        if group in cfg and OmegaConf.get_type(cfg[group]) is schema:
            checked(schema, cfg[group], group)
    validate(cfg)


def run_app(cfg: DictConfig, validate: Callable[[DictConfig], None], work: Callable[[DictConfig, Path], Any]):
    """:func:`check_config`, then ``work(cfg, run_dir)`` in Hydra's run folder; returns (result, run_dir).

    A bad config or checkpoint, or a dead collector worker, ends the app with one line naming the key,
    file or worker, not a traceback, whether ``validate`` or the work finds it.
    """
    try:
        check_config(cfg, validate)
    except ConfigError as err:
        raise SystemExit(f"config error: {err}") from None
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        return work(cfg, run_dir), run_dir
    except ConfigError as err:
        raise SystemExit(f"config error: {err}") from None
    except (CheckpointError, CollectorError) as err:
        raise SystemExit(f"error: {err}") from None
