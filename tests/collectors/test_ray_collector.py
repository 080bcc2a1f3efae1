"""torchrl's RayCollector on a local Ray cluster started here: batches shaped as MultiSyncCollector's (one worker's
batch per worker, stacked; checked in this process, with no worker processes to spawn),
weights and epsilon reaching the remote workers, actors that cannot get their CPUs failing within the start-up
timeout, and a training through ``train.collector=ray`` that a killed actor ends with a checkpoint and a clear error."""

from __future__ import annotations

import re
import threading
import time
from functools import partial

import pytest
import torch
from tensordict.nn import TensorDictSequential
from torchrl.collectors import Collector
from torchrl.modules import EGreedyModule

import abn_torchrl.train_dqn
from abn_torchrl.agents import build_network, load_dqn
from abn_torchrl.app import check_config
from abn_torchrl.checkpoint import load_checkpoint
from abn_torchrl.collectors import CollectorError, make_collector, ray_init_config, sync_weights
from abn_torchrl.modules import make_q_actor
from abn_torchrl.train_dqn import make_training_env, train, validate

pytestmark = pytest.mark.slow

TINY = [
    "env.layout=[living_room]", "env.image_size=16", "env.max_steps=20", "env.planner_min_iterations=200",
    "model.channels=[8,16,16]", "model.hidden=32", "train.num_workers=2", "train.frames_per_batch=32",
    "train.batch_size=16", "train.learning_starts=32", "train.eval_episodes=1",
]  # fmt: skip
LOCAL_RAY = {"address": None, "num_cpus": 2, "cpus_per_worker": 1, "runtime_env": None, "start_timeout_s": 120}


@pytest.fixture(scope="module")
def local_ray():
    import ray

    ray.init(**ray_init_config(LOCAL_RAY), log_to_driver=False)
    yield ray
    ray.shutdown()


def structure(batch) -> dict:
    return {key: (tuple(value.shape), value.dtype) for key, value in batch.items(True, True)}


def test_ray_batches_have_the_multisync_structure_and_follow_the_weights(compose_config, local_ray):
    cfg = compose_config("train_dqn", TINY)
    network = build_network(cfg)
    actor = make_q_actor(network)
    egreedy = EGreedyModule(actor.spec, eps_init=1.0, eps_end=0.0, annealing_num_steps=1)
    policy = TensorDictSequential(actor, egreedy)
    env_fn = partial(make_training_env, dict(cfg.env), 1)
    seeds = [{"seed": 0}]  # one actor (each takes ~10 s to start); the training below runs two

    one_worker = Collector(env_fn(), policy, frames_per_batch=16, total_frames=16)  # a MultiSync worker's batch,
    expected = torch.stack([next(iter(one_worker))])  # in this process: stacked as MultiSync stacks its workers'
    one_worker.shutdown()

    ray_collector = make_collector("ray", env_fn, policy, seeds, frames_per_batch=16, total_frames=32,
                                   ray_cfg=LOCAL_RAY)  # fmt: skip
    batches = iter(ray_collector)
    first = next(batches)
    assert first.batch_size == expected.batch_size == torch.Size([1, 16])
    assert structure(first) == structure(expected)
    assert first["action"].unique().numel() > 1  # epsilon 1: random actions
    egreedy.step(1)  # epsilon -> 0
    with torch.no_grad():
        network.head[-1].bias.copy_(torch.tensor([0.0, 0.0, 1e6]))  # greedy action: always 2
    sync_weights(ray_collector)
    second = next(batches)
    ray_collector.shutdown()
    assert (second["action"] == 2).all()


def test_actors_that_cannot_get_their_cpus_fail_within_the_start_timeout(compose_config, local_ray):
    # as on a cluster too small for them (with train.ray.address, validate cannot count its CPUs)
    cfg = compose_config("train_dqn", TINY)
    actor = make_q_actor(build_network(cfg))
    policy = TensorDictSequential(actor, EGreedyModule(actor.spec, eps_init=1.0, eps_end=1.0))
    env_fn = partial(make_training_env, dict(cfg.env), 1)
    seeds, started = [{"seed": i} for i in range(3)], time.monotonic()
    with pytest.raises(CollectorError, match=r"could not start 3 collector actors x 1 CPUs within 2 s .* has 2 CPUs"):
        make_collector("ray", env_fn, policy, seeds, 48, 96, LOCAL_RAY | {"start_timeout_s": 2})
    assert time.monotonic() - started < 30
    deadline = time.monotonic() + 10
    while local_ray.available_resources().get("CPU") != 2:  # the reservation is given back
        assert time.monotonic() < deadline, local_ray.available_resources()
        time.sleep(0.1)


def test_a_training_collects_with_ray_and_a_killed_actor_ends_it_with_a_checkpoint_and_a_clear_error(
    compose_config, local_ray, tmp_path, monkeypatch
):
    """A short training through ``train.collector=ray`` up to its first checkpoint (Ray actors take ~10 s each
    to start, so one training serves both parts), then one actor killed."""
    collectors = []

    def keep(*args, **kwargs):
        collectors.append(make_collector(*args, **kwargs))
        return collectors[-1]

    monkeypatch.setattr(abn_torchrl.train_dqn, "make_collector", keep)
    every = ["train.checkpoint_every_frames=64", "train.eval_every_frames=100000"]
    cfg = compose_config("train_dqn", [*TINY, "train.collector=ray", "train.frames=100000", *every])
    check_config(cfg, validate)
    checkpoint, killed = tmp_path / "checkpoints" / "dqn.pt", []

    def kill_an_actor_after_the_first_checkpoint():
        deadline = time.monotonic() + 300
        while not checkpoint.is_file() and time.monotonic() < deadline:
            time.sleep(0.05)
        local_ray.kill(collectors[0].remote_collectors[0])
        killed.append(time.monotonic())

    threading.Thread(target=kill_an_actor_after_the_first_checkpoint, daemon=True).start()
    with pytest.raises(CollectorError, match=r"(the collector failed|could not update the collector's weights)") as err:
        train(cfg, tmp_path)
    print(f"killed actor -> error in {time.monotonic() - killed[0]:.1f} s")
    assert killed and time.monotonic() - killed[0] < 60  # the bound: an error, never a hang
    stopped_at = int(re.search(r"training stopped at (\d+) frames", str(err.value)).group(1))
    saved = load_checkpoint(checkpoint, "dqn")
    assert saved["frames"] == stopped_at >= 64 and saved["updates"] > 0
    _, stored = load_dqn(checkpoint)
    assert stored.train.collector == "ray"
