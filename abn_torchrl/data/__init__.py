"""Replay components that torchrl's installed build cannot provide here, the replay buffer in checkpoints, and the
oracle's demonstrations (DQfD)."""

from abn_torchrl.data.demonstrations import oracle_demonstrations
from abn_torchrl.data.replay_checkpoint import load_replay, replay_dir, save_replay
from abn_torchrl.data.samplers import ProportionalSampler

__all__ = ["ProportionalSampler", "load_replay", "oracle_demonstrations", "replay_dir", "save_replay"]
