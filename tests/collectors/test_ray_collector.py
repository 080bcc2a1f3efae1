"""torchrl's RayCollector on a local Ray cluster started here: the same batches as MultiSyncCollector's,
weights and epsilon reaching the remote workers, and a short training through ``train.collector=ray``."""

from __future__ import annotations

from functools import partial

import pytest
import torch
from tensordict.nn import TensorDictSequential
from torchrl.modules import EGreedyModule

from abn_torchrl.collectors import make_collector, ray_init_config, sync_weights
from abn_torchrl.modules import make_q_actor
from abn_torchrl.train_dqn import build_network, load_dqn, make_training_env, train, validate

pytestmark = pytest.mark.slow

TINY = [
    "env.layout=[living_room]", "env.image_size=16", "env.max_steps=20", "env.planner_min_iterations=200",
    "model.channels=[8,16,16]", "model.hidden=32", "train.num_workers=2", "train.frames_per_batch=32",
    "train.batch_size=16", "train.learning_starts=32", "train.eval_episodes=1",
]  # fmt: skip
LOCAL_RAY = {"address": None, "num_cpus": 2, "cpus_per_worker": 1, "runtime_env": None}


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
    seeds = [{"seed": 0}, {"seed": 1}]

    multisync = make_collector("multisync", env_fn, policy, seeds, frames_per_batch=32, total_frames=32)
    expected = next(iter(multisync))
    multisync.shutdown()

    ray_collector = make_collector("ray", env_fn, policy, seeds, frames_per_batch=32, total_frames=64,
                                   ray_cfg=LOCAL_RAY)  # fmt: skip
    batches = iter(ray_collector)
    first = next(batches)
    assert first.batch_size == expected.batch_size == torch.Size([2, 16])
    assert structure(first) == structure(expected)
    assert first["action"].unique().numel() > 1  # epsilon 1: random actions
    egreedy.step(1)  # epsilon -> 0
    with torch.no_grad():
        network.head[-1].bias.copy_(torch.tensor([0.0, 0.0, 1e6]))  # greedy action: always 2
    sync_weights(ray_collector)
    second = next(batches)
    ray_collector.shutdown()
    assert (second["action"] == 2).all()


def test_a_short_training_collects_with_ray(compose_config, local_ray, tmp_path):
    cfg = compose_config("train_dqn", [*TINY, "train.collector=ray", "train.num_workers=1", "train.frames=128"])
    validate(cfg)
    summary = train(cfg, tmp_path)
    assert summary["frames"] == 128 and summary["updates"] > 0
    _, saved = load_dqn(tmp_path / "checkpoints" / "dqn.pt")
    assert saved.train.collector == "ray"
