"""Replay components that torchrl's installed build cannot provide here, the replay buffer in checkpoints, and the
teachers' demonstrations (DQfD)."""

from abn_torchrl.data.demonstrations import TEACHERS, demonstrations
from abn_torchrl.data.replay_checkpoint import load_replay, replay_dir, save_replay
from abn_torchrl.data.samplers import ProportionalSampler

__all__ = ["TEACHERS", "ProportionalSampler", "demonstrations", "load_replay", "replay_dir", "save_replay"]
