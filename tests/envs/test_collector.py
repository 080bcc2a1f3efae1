"""The env inside torchrl collectors: one process and two spawned workers, each with its own scene."""

from __future__ import annotations

from functools import partial

import pytest
import torch
from torchrl.collectors import Collector, MultiSyncCollector
from torchrl.envs.utils import RandomPolicy

from abn_torchrl.envs import make_env

CFG = {"input": "semantic", "layout": ["living_room", "bedroom_corridor"], "image_size": 16, "max_steps": 40}


def collect(collector, batches: int) -> list:
    out = []
    for i, batch in enumerate(collector):
        out.append(batch)
        if i + 1 == batches:
            break
    collector.shutdown()
    return out


def test_in_process_collector_yields_network_inputs():
    env_fn = partial(make_env, CFG, seed=0)
    collector = Collector(
        env_fn,
        RandomPolicy(env_fn().action_spec),
        frames_per_batch=50,
        total_frames=-1,
        auto_register_policy_transforms=False,
    )
    (batch,) = collect(collector, 1)
    assert batch["image"].shape == (50, 3, 16, 16)
    assert batch["next", "subgoal_features"].shape == (50, 2)
    assert batch["action"].dtype == torch.int64


@pytest.mark.slow
def test_two_worker_sync_collector_runs_and_episodes_reset():
    env_fn = partial(make_env, CFG)
    policy = RandomPolicy(env_fn().action_spec)
    collector = MultiSyncCollector(
        [env_fn, env_fn], policy, frames_per_batch=120, total_frames=-1, auto_register_policy_transforms=False
    )
    collector.set_seed(3)
    batches = collect(collector, 3)
    for batch in batches:
        assert batch.numel() == 120
        assert batch["next", "image"].shape[-3:] == (3, 16, 16)
        assert batch["next", "reward"].shape[-1] == 1
    dones = torch.cat([b["next", "done"].reshape(-1) for b in batches])
    assert dones.any()  # episodes ended (crash, success or truncation) and the workers reset them
    images = torch.cat([b["image"].reshape(-1, 3, 16, 16) for b in batches])
    assert torch.allclose(images.sum(1), torch.ones(1))  # one-hot semantics in every frame
