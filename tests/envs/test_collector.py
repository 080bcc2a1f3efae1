"""The env inside a torchrl collector in this process (two spawned workers, each with its own scene, are checked
in ``tests/test_train_dqn.py``'s weight-sync test, which pays their start-up once)."""

from __future__ import annotations

from functools import partial

import torch
from torchrl.collectors import Collector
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
