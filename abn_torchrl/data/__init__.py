"""Replay components that torchrl's installed build cannot provide here, the replay buffer in checkpoints, the
teachers' demonstrations (DQfD), the sequences a recurrent network replays and DrQ's shifts of replayed images."""

from abn_torchrl.data.augmentation import random_shift, shift_images
from abn_torchrl.data.demonstrations import TEACHERS, demonstrations
from abn_torchrl.data.replay_checkpoint import load_replay, replay_dir, save_replay
from abn_torchrl.data.samplers import ProportionalSampler
from abn_torchrl.data.sequences import LOSS_MASK_KEY, as_sequences

__all__ = [
    "LOSS_MASK_KEY",
    "TEACHERS",
    "ProportionalSampler",
    "as_sequences",
    "demonstrations",
    "load_replay",
    "random_shift",
    "replay_dir",
    "save_replay",
    "shift_images",
]
