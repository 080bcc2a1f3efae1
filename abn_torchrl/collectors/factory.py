"""Build the collector that ``train.collector`` names, and turn a dead worker into one clear error.

- ``multisync``: torchrl's ``Collector`` in this process (one worker) or ``MultiSyncCollector`` with one
  spawned process, hence one SAPIEN scene, per worker.
- ``ray``: torchrl's ``RayCollector`` with one remote ``Collector`` per worker, each a Ray actor that
  builds its own env and SAPIEN scene, on a local Ray instance or a cluster (``docs/scale.md``).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping
from typing import Any

from tensordict import TensorDictBase
from torchrl.collectors import BaseCollector, Collector, MultiSyncCollector

COLLECTORS = ("multisync", "ray")


class CollectorError(RuntimeError):
    """A collector worker died or failed; the batches cannot go on."""


def ray_init_config(ray_cfg: Mapping[str, Any]) -> dict[str, Any]:
    """``ray.init`` arguments: join the cluster at ``address``, or start Ray here with ``num_cpus``.

    Never starts the dashboard; usage statistics are off unless ``RAY_USAGE_STATS_ENABLED`` says otherwise.
    """
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    config = {"address": ray_cfg["address"], "include_dashboard": False, "runtime_env": ray_cfg["runtime_env"]}
    if ray_cfg["address"] is None:  # a cluster has its own CPU count; ray.init refuses num_cpus there
        config["num_cpus"] = ray_cfg["num_cpus"]
    return config


def make_collector(
    kind: str,
    env_fn: Callable,
    policy,
    worker_kwargs: list[dict],
    frames_per_batch: int,
    total_frames: int,
    ray_cfg: Mapping[str, Any] | None = None,
) -> BaseCollector:
    """A synchronous collector of ``frames_per_batch`` frames over ``len(worker_kwargs)`` workers; worker i
    builds its env with ``env_fn(**worker_kwargs[i])``."""
    if kind == "ray":
        from torchrl.collectors.distributed import RayCollector

        collector = RayCollector(
            [env_fn] * len(worker_kwargs),
            policy,
            collector_class=Collector,
            collector_kwargs=[
                {"create_env_kwargs": kw, "auto_register_policy_transforms": False} for kw in worker_kwargs
            ],  # fmt: skip
            remote_configs={"num_cpus": ray_cfg["cpus_per_worker"]},
            ray_init_config=ray_init_config(ray_cfg),
            frames_per_batch=frames_per_batch,
            total_frames=total_frames,
            sync=True,
        )
        collector.update_policy_weights_()  # the first sync; later ones ship the weights and epsilon
        return collector
    if len(worker_kwargs) == 1:
        return Collector(
            env_fn,
            policy,
            create_env_kwargs=worker_kwargs[0],
            frames_per_batch=frames_per_batch,
            total_frames=total_frames,
            auto_register_policy_transforms=False,
        )
    return MultiSyncCollector(
        [env_fn] * len(worker_kwargs),
        policy,
        create_env_kwargs=worker_kwargs,
        frames_per_batch=frames_per_batch,
        total_frames=total_frames,
        auto_register_policy_transforms=False,
    )


def collect(collector: BaseCollector) -> Iterator[TensorDictBase]:
    """``collector``'s batches; a failure inside it (torchrl's "process failed" for a dead worker process,
    Ray's actor errors, a worker that stops answering) is a :class:`CollectorError`."""
    batches = iter(collector)
    while True:
        try:
            batch = next(batches)
        except StopIteration:
            return
        except Exception as err:
            raise CollectorError(f"the collector failed: {type(err).__name__}: {err}") from err
        yield batch


def sync_weights(collector: BaseCollector) -> None:
    """Push the policy's weights (and its epsilon buffer) to the workers; a dead worker is a CollectorError."""
    try:
        collector.update_policy_weights_()
    except Exception as err:
        raise CollectorError(f"could not update the collector's weights: {type(err).__name__}: {err}") from err
