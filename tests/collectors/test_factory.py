"""The collector factory's fault handling: a worker process that has exited is named at once by the weight
update, instead of torchrl waiting its 60 s acknowledgement timeout for an answer that cannot come."""

from __future__ import annotations

import os
import signal
import time
from functools import partial

import pytest
from tensordict.nn import TensorDictSequential
from torchrl.modules import EGreedyModule

from abn_torchrl.agents import build_network
from abn_torchrl.collectors import CollectorError, make_collector, sync_weights
from abn_torchrl.modules import make_q_actor
from abn_torchrl.train_dqn import make_training_env

TINY = ["env.layout=[living_room]", "env.image_size=16", "env.max_steps=20", "env.planner_min_iterations=200",
        "model.channels=[8,16,16]", "model.hidden=32"]  # fmt: skip


@pytest.mark.slow
def test_a_weight_update_to_an_exited_worker_fails_at_once_naming_it(compose_config):
    cfg = compose_config("train_dqn", TINY)
    actor = make_q_actor(build_network(cfg))
    policy = TensorDictSequential(actor, EGreedyModule(actor.spec, eps_init=1.0, eps_end=0.0, annealing_num_steps=1))
    collector = make_collector("multisync", partial(make_training_env, dict(cfg.env), 1), policy,
                               [{"seed": 0}, {"seed": 1}], frames_per_batch=32, total_frames=-1)  # fmt: skip
    try:
        next(iter(collector))
        sync_weights(collector)  # both alive: answers
        os.kill(collector.procs[1].pid, signal.SIGKILL)
        collector.procs[1].join(timeout=10)
        started = time.monotonic()
        with pytest.raises(CollectorError, match=r"\(worker 1 is not running\): its process exited"):
            sync_weights(collector)
        assert time.monotonic() - started < 5
    finally:
        collector.procs[1].kill()  # already dead; keeps shutdown from waiting on it
        collector.shutdown()
