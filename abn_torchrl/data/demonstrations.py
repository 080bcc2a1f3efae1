"""Demonstrations for DQfD: the privileged oracle driving the training env, collected as a DQN collects."""

from __future__ import annotations

from collections.abc import Callable, Iterator

from tensordict import TensorDictBase
from torchrl.collectors import Collector
from torchrl.envs import EnvBase

from abn_torchrl.envs.follower import baseline_policy


def oracle_demonstrations(
    env_fn: Callable[[], EnvBase], frames: int, frames_per_batch: int
) -> Iterator[TensorDictBase]:
    """``frames`` steps of the oracle (:class:`~abn_torchrl.envs.follower.OracleFollower`: it plans on the true
    map, clutter included) in the env ``env_fn()`` builds, as torchrl ``Collector`` batches of
    ``frames_per_batch``: the same keys, trajectory ids and automatic resets as the DQN's own batches, so they
    go through the same n-step transform into a replay buffer. The observations are the camera's; only the
    actions come from the map the agent never sees."""
    env = env_fn()
    collector = Collector(env, baseline_policy("oracle", env), frames_per_batch=frames_per_batch,
                          total_frames=frames, auto_register_policy_transforms=False)  # fmt: skip
    try:
        yield from collector
    finally:
        collector.shutdown()  # closes env too
