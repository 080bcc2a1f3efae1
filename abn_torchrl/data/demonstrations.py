"""Demonstrations for DQfD: a scripted teacher driving the training env, collected as a DQN collects."""

from __future__ import annotations

from collections.abc import Callable, Iterator

from tensordict import TensorDictBase
from torchrl.collectors import Collector
from torchrl.envs import EnvBase

from abn_torchrl.envs.follower import baseline_policy

TEACHERS = ("replanner", "geodesic", "oracle")  # the scripted drivers that reach the goal round the clutter


def demonstrations(
    env_fn: Callable[[], EnvBase], teacher: str, frames: int, frames_per_batch: int
) -> Iterator[TensorDictBase]:
    """``frames`` steps of ``teacher`` (``TEACHERS``) in the env ``env_fn()`` builds, as torchrl ``Collector``
    batches of ``frames_per_batch``: the same keys, trajectory ids and automatic resets as the DQN's own
    batches, so they go through the same n-step transform into a replay buffer. The observations are the
    camera's; the actions come from the teacher's plan: the ``replanner``
    (:class:`~abn_torchrl.envs.follower.Replanner`) and the ``geodesic`` teacher
    (:class:`~abn_torchrl.envs.follower.GeodesicTeacher`) know the map and the clutter they have seen, what the
    agent could know; the ``oracle``'s (:class:`~abn_torchrl.envs.follower.OracleFollower`) knows all the
    clutter from the first step, which no camera agent can imitate everywhere."""
    if teacher not in TEACHERS:
        raise ValueError(f"unknown teacher {teacher!r}; choose one of {list(TEACHERS)}")
    env = env_fn()
    collector = Collector(env, baseline_policy(teacher, env), frames_per_batch=frames_per_batch,
                          total_frames=frames, auto_register_policy_transforms=False)  # fmt: skip
    try:
        yield from collector
    finally:
        collector.shutdown()  # closes env too
