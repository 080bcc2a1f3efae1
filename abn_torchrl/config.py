"""Configuration checks shared by the Hydra apps: fail before any work, naming the key."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"
# ${abn.sum:a,b,...} in the configs: e.g. the Slurm launcher's cpus_per_task = train.num_workers + 1
OmegaConf.register_new_resolver("abn.sum", lambda *values: sum(values), replace=True)


def compose_app(name: str, overrides: Iterable[str] = (), return_hydra_config: bool = False) -> DictConfig:
    """The config of the app ``name`` (a file of ``conf/``, e.g. ``train_dqn``) composed outside a Hydra run,
    with ``overrides`` in Hydra's syntax (and the ``hydra`` node if ``return_hydra_config``): for benchmarks,
    scripts and tests."""
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return compose(config_name=name, overrides=list(overrides), return_hydra_config=return_hydra_config)


class ConfigError(ValueError):
    """A configuration value that cannot work; the message names the key."""


class StageJob:
    """Base of a stage's inputs, a dataclass whose field names are config keys: the app builds it with
    :meth:`from_config`, the pipeline from its own sub-trees."""

    @classmethod
    def from_config(cls, cfg: Mapping):
        return cls(**{f.name: cfg[f.name] for f in dataclasses.fields(cls) if f.name in cfg})

    def to_dict(self) -> dict:
        """Plain values, as a result file records them."""
        return {name: OmegaConf.to_container(value, resolve=True) if OmegaConf.is_config(value) else value
                for name, value in vars(self).items()}  # fmt: skip


def require_positive_int(value: Any, key: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
        raise ConfigError(f"{key} must be a positive integer, got {value!r}")
    return value


def require_number(value: Any, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{key} must be a number, got {value!r}")
    return value


def require_collected_frames(value: Any, key: str) -> int:
    """A number of states gathered by one collector in batches of up to 500: at most 500 or a multiple of it."""
    require_positive_int(value, key)
    if value > 500 and value % 500:
        raise ConfigError(f"{key} ({value}) must be at most 500 or a multiple of 500 (collector batches)")
    return value


def require_choices(values: Iterable[Any], allowed: Iterable[Any], key: str) -> list:
    values, allowed = list(values), list(allowed)
    unknown = [v for v in values if v not in allowed]
    if unknown or not values:
        raise ConfigError(f"{key}: unknown or empty {unknown or values}; choose from {allowed}")
    return values


def require_disjoint_seeds(key: str, seeds: range, taken: Mapping[str, range]) -> None:
    """Episode seeds ``seeds`` (of config key ``key``) must not overlap any range in ``taken``
    (``{what uses it: its seeds}``): held-out episodes stay held out."""
    for what, other in taken.items():
        if seeds.start < other.stop and other.start < seeds.stop:
            raise ConfigError(f"{key}: episode seeds [{seeds.start}, {seeds.stop}) overlap the seeds of {what} "
                              f"[{other.start}, {other.stop}); choose {key} outside that range")  # fmt: skip


def require_ordered_seeds(seeds: Mapping[str, Any]) -> None:
    """The ``seeds`` group: non-negative integers, strictly increasing in the group's order, so that every
    stage's episodes start past the previous stage's."""
    previous = None
    for key, value in seeds.items():
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ConfigError(f"seeds.{key} must be a non-negative integer, got {value!r}")
        if previous is not None and value <= seeds[previous]:
            raise ConfigError(f"seeds.{key} ({value}) must be above seeds.{previous} ({seeds[previous]}): "
                              "the stages' episode ranges must stay disjoint")  # fmt: skip
        previous = key


def flat_keys(node: object, prefix: str = "") -> dict[str, object]:
    """A nested config as ``{"a.b.c": value}`` (an empty mapping is one value)."""
    if isinstance(node, Mapping) and node:
        return {k: v for key, value in node.items() for k, v in flat_keys(value, f"{prefix}{key}.").items()}
    return {prefix.removesuffix("."): node}
