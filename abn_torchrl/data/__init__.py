"""Replay components that torchrl's installed build cannot provide here, and the replay buffer in checkpoints."""

from abn_torchrl.data.replay_checkpoint import load_replay, replay_dir, save_replay
from abn_torchrl.data.samplers import ProportionalSampler

__all__ = ["ProportionalSampler", "load_replay", "replay_dir", "save_replay"]
