"""Shared fixtures: composing the Hydra configs of the apps as a user would.

Every test process, and every process a test starts, runs torch on one thread: pytest-xdist already
gives each core a process, and two threads per process on two cores made every small tensor operation
wait for the other process's thread (one test: 42 s with two threads, 2.5 s with one, the machine busy).
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before torch is imported here or in a child process

import pytest
import torch

from abn_torchrl.config import compose_app

torch.set_num_threads(int(os.environ["OMP_NUM_THREADS"]))


def pytest_collection_modifyitems(items):
    """The tests marked ``slow`` (multi-process, 10-40 s each) first, in their files' order: pytest-xdist's
    workers then share them out early instead of one worker ending the run on a long test."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


@pytest.fixture
def compose_config():
    """``compose_config("train_dqn", ["train.frames=300", ...])`` -> the composed DictConfig."""

    def _compose(name: str, overrides: list[str]):
        return compose_app(name, overrides)

    return _compose


class EnvRead(Exception):
    """Stops an app once it has built the env config it collects in."""


@pytest.fixture
def stop_at_env(monkeypatch):
    """``collected, stop = stop_at_env("abn_torchrl.distill.collect_dataset")``: that collection function (called
    with a DQN and an env config) now records the env config in ``collected`` and raises ``stop``, so a test reads
    the env an app would collect in without collecting."""

    def _stop(target: str):
        collected = []

        def collect(dqn, env_cfg, *args, **kwargs):
            collected.append(env_cfg)
            raise EnvRead

        monkeypatch.setattr(target, collect)
        return collected, EnvRead

    return _stop


@pytest.fixture
def scripted():
    """``scripted([0, 1, 1])`` (or a tensor of actions) -> a policy for ``env.rollout`` that plays them in turn."""

    def _policy(actions):
        steps = iter(actions)

        def policy(td):
            td["action"] = torch.as_tensor(next(steps))
            return td

        return policy

    return _policy


TINY_DQN = [
    "env.layout=[living_room]", "env.image_size=16", "env.max_steps=20", "env.planner_min_iterations=200",
    "model.channels=[8,16,16]", "model.hidden=32", "train.frames=64", "train.num_workers=1",
    "train.collector=multisync", "train.frames_per_batch=32", "train.batch_size=16", "train.learning_starts=32",
    "train.eval_episodes=1",
]  # fmt: skip


@pytest.fixture(scope="session")
def tiny_dqn_run(tmp_path_factory):
    """The folder of a real, tiny train_dqn run (64 frames), shared by the tests that need an agent."""
    from abn_torchrl.train_dqn import train

    cfg = compose_app("train_dqn", TINY_DQN)
    run = tmp_path_factory.mktemp("tiny_dqn")
    train(cfg, run)
    return run


@pytest.fixture(scope="session")
def margin_dqn(tiny_dqn_run, tmp_path_factory):
    """:func:`tiny_dqn_run`'s network, stored as if it had trained with ``env.collision_margin=0.08``."""
    from abn_torchrl.checkpoint import load_checkpoint, save_checkpoint

    stored = load_checkpoint(tiny_dqn_run, "dqn")
    stored["config"]["env"]["collision_margin"] = 0.08
    return save_checkpoint(tmp_path_factory.mktemp("margin_dqn") / "dqn.pt", stored)


TINY_DISTILL = ["distill.frames=300", "distill.epochs=2", "distill.milestones=[1]", "maps.sweep_images=6",
                "maps.gif_max_steps=4"]  # fmt: skip


@pytest.fixture(scope="session")
def tiny_distill_run(tiny_dqn_run, tmp_path_factory):
    """The folder of a real, tiny distill run on :func:`tiny_dqn_run`, and its result."""
    from abn_torchrl.distill import DistillJob, distill

    cfg = compose_app("distill", [f"dqn_checkpoint={tiny_dqn_run}", *TINY_DISTILL])
    run = tmp_path_factory.mktemp("tiny_distill")
    return run, distill(DistillJob.from_config(cfg), run)
