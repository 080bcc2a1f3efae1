"""Build the collector that ``train.collector`` names, and turn a dead worker into one clear error.

- ``multisync``: torchrl's ``Collector`` in this process (one worker) or ``MultiSyncCollector`` with one
  spawned process, hence one SAPIEN scene, per worker; the workers wait while the learner updates.
- ``multiasync``: torchrl's ``MultiAsyncCollector``, one spawned process per worker (also for one): each
  worker's batches are handed over as they are ready and the workers go on collecting while the
  learner updates, with the weights of the last sync (at most one batch behind).
- ``ray``: torchrl's ``RayCollector`` with one remote ``Collector`` per worker, each a Ray actor that
  builds its own env and SAPIEN scene, on a local Ray instance or a cluster (``docs/scale.md``). The
  actors' CPUs are reserved first, as one Ray placement group, within ``start_timeout_s``: a cluster
  too small for them is an error, not a wait without end.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping
from typing import Any

from tensordict import TensorDictBase
from torchrl.collectors import BaseCollector, Collector, MultiAsyncCollector, MultiSyncCollector
from torchrl.collectors.distributed import RayCollector
from torchrl.weight_update import SharedMemWeightSyncScheme

COLLECTORS = ("multisync", "multiasync", "ray")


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
    """The ``kind`` of collector (``COLLECTORS``) of ``frames_per_batch`` frames per batch over
    ``len(worker_kwargs)`` workers; worker i builds its env with ``env_fn(**worker_kwargs[i])``."""
    if kind == "ray":
        return ReservedRayCollector.start(env_fn, policy, worker_kwargs, frames_per_batch, total_frames, ray_cfg)
    if kind == "multisync" and len(worker_kwargs) == 1:
        return Collector(
            env_fn,
            policy,
            create_env_kwargs=worker_kwargs[0],
            frames_per_batch=frames_per_batch,
            total_frames=total_frames,
            auto_register_policy_transforms=False,
        )
    collector_class = MultiAsyncCollector if kind == "multiasync" else MultiSyncCollector
    return collector_class(
        [env_fn] * len(worker_kwargs),
        policy,
        create_env_kwargs=worker_kwargs,
        frames_per_batch=frames_per_batch,
        total_frames=total_frames,
        auto_register_policy_transforms=False,
        # workers keep a private copy of the weights, replaced only by sync_weights between two policy
        # calls: no policy call reads a half-applied optimiser step (torchrl's default from 0.16)
        weight_sync_schemes={"policy": SharedMemWeightSyncScheme(atomic=True)},
    )


class ReservedRayCollector(RayCollector):
    """torchrl's ``RayCollector`` whose actors run in a placement group reserved before they start.

    ``RayCollector`` itself waits for its actors without a bound: on a cluster with too few free CPUs
    its construction never returns. :meth:`start` reserves one bundle of ``cpus_per_worker`` CPUs per
    actor first and waits at most ``start_timeout_s`` for all of them; the actors are then placed in
    those bundles, so they can start at once. :meth:`shutdown` frees the reservation (and the Ray
    instance, if this process started it).
    """

    _group = None
    _owns_ray = False

    @classmethod
    def start(
        cls,
        env_fn: Callable,
        policy,
        worker_kwargs: list[dict],
        frames_per_batch: int,
        total_frames: int,
        ray_cfg: Mapping[str, Any],
    ) -> ReservedRayCollector:
        import ray
        from ray.util.scheduling_strategies import PlacementGroupSchedulingStrategy

        owns_ray, group = not ray.is_initialized(), None
        try:
            if owns_ray:
                ray.init(**ray_init_config(ray_cfg))
            group = reserve_ray_cpus(len(worker_kwargs), ray_cfg["cpus_per_worker"], ray_cfg["start_timeout_s"])
            collector = cls(
                [env_fn] * len(worker_kwargs),
                policy,
                collector_class=Collector,
                collector_kwargs=[
                    {"create_env_kwargs": kw, "auto_register_policy_transforms": False} for kw in worker_kwargs
                ],  # fmt: skip
                remote_configs=[
                    {
                        "num_cpus": ray_cfg["cpus_per_worker"],
                        "scheduling_strategy": PlacementGroupSchedulingStrategy(group, placement_group_bundle_index=i),
                    }
                    for i in range(len(worker_kwargs))
                ],  # fmt: skip
                ray_init_config=ray_init_config(ray_cfg),
                frames_per_batch=frames_per_batch,
                total_frames=total_frames,
                sync=True,
            )
            collector._group, collector._owns_ray = group, owns_ray
            collector.update_policy_weights_()  # the first sync; later ones ship the weights and epsilon
        except BaseException as err:
            _release(group, owns_ray)
            if isinstance(err, Exception) and not isinstance(err, CollectorError):
                raise CollectorError(f"the Ray collector actors did not start: {type(err).__name__}: {err}") from err
            raise
        return collector

    def shutdown(self, timeout: float | None = None, shutdown_ray: bool = False) -> None:
        super().shutdown(timeout=timeout, shutdown_ray=False)
        group, owns_ray, self._group, self._owns_ray = self._group, self._owns_ray, None, False
        _release(group, owns_ray or shutdown_ray)


def reserve_ray_cpus(workers: int, cpus_per_worker: float, timeout_s: float):
    """A Ray placement group of ``workers`` bundles of ``cpus_per_worker`` CPUs (spread over the nodes
    when it can), ready within ``timeout_s`` seconds, or a :class:`CollectorError` saying what is missing."""
    import ray
    from ray.util.placement_group import placement_group, remove_placement_group

    group = placement_group([{"CPU": cpus_per_worker}] * workers, strategy="SPREAD")
    ready, _ = ray.wait([group.ready()], timeout=timeout_s)
    if not ready:
        remove_placement_group(group)
        total, free = ray.cluster_resources().get("CPU", 0), ray.available_resources().get("CPU", 0)
        raise CollectorError(
            f"Ray could not start {workers} collector actors x {cpus_per_worker:g} CPUs within {timeout_s:g} s "
            f"(train.ray.start_timeout_s): the cluster has {total:g} CPUs, {free:g} free; lower train.num_workers or "
            "train.ray.cpus_per_worker, add nodes, or wait longer"
        )
    return group


def _release(group, shutdown_ray: bool) -> None:
    import ray
    from ray.util.placement_group import remove_placement_group

    if group is not None and ray.is_initialized():
        remove_placement_group(group)
    if shutdown_ray and ray.is_initialized():
        ray.shutdown()


def _not_running(dead: list[int]) -> str:
    return ", ".join(f"worker {i} is not running" for i in dead)


def dead_workers(collector: BaseCollector) -> list[int]:
    """Indices of the collector's worker processes known to have exited (a process torchrl has already
    closed cannot be asked and is left out)."""
    dead = []
    for i, proc in enumerate(getattr(collector, "procs", None) or []):
        try:
            if not proc.is_alive():
                dead.append(i)
        except ValueError:  # closed
            continue
    return dead


def collect(collector: BaseCollector) -> Iterator[TensorDictBase]:
    """``collector``'s batches; a failure inside it (torchrl's "process failed" for a dead worker process,
    Ray's actor errors, a worker that stops answering) is a :class:`CollectorError` naming the worker
    processes that are no longer alive."""
    batches = iter(collector)
    while True:
        try:
            batch = next(batches)
        except StopIteration:
            return
        except Exception as err:
            dead = dead_workers(collector)
            where = f" ({_not_running(dead)})" if dead else ""
            raise CollectorError(f"the collector failed{where}: {type(err).__name__}: {err}") from err
        yield batch


def sync_weights(collector: BaseCollector) -> None:
    """Push the policy's weights (and its epsilon buffer) to the workers; a dead worker is a CollectorError.

    The workers are asked first: torchrl waits up to its weight-sync timeout (60 s) for every worker's
    acknowledgement, so an update sent to a worker that has exited would stall training that long."""
    dead = dead_workers(collector)
    if dead:
        raise CollectorError(
            f"the collector failed ({_not_running(dead)}): its process exited before the weight update"
        )
    try:
        collector.update_policy_weights_()
    except Exception as err:
        raise CollectorError(f"could not update the collector's weights: {type(err).__name__}: {err}") from err
