"""The training collectors: torchrl's local ones on this machine, its Ray collector past it."""

from abn_torchrl.collectors.factory import (
    COLLECTORS,
    CollectorError,
    collect,
    make_collector,
    ray_init_config,
    sync_weights,
)

__all__ = ["COLLECTORS", "CollectorError", "collect", "make_collector", "ray_init_config", "sync_weights"]
