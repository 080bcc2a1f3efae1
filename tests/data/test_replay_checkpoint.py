"""The replay buffer beside a checkpoint: saved and loaded whole (prioritized sampler included), swapped in
so a stale or half-written copy never counts, and a copy from another frame count not used."""

from __future__ import annotations

import json

import pytest
import torch
from tensordict import TensorDict
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

from abn_torchrl.checkpoint import CheckpointError
from abn_torchrl.data import ProportionalSampler, load_replay, replay_dir, save_replay


def buffer(capacity: int = 64, prioritized: bool = False) -> TensorDictReplayBuffer:
    sampler = ProportionalSampler(capacity, 0.5, 0.5) if prioritized else None
    return TensorDictReplayBuffer(storage=LazyTensorStorage(capacity), sampler=sampler, batch_size=4)


def transitions(n: int, start: int = 0) -> TensorDict:
    ids = torch.arange(start, start + n)
    image = (ids % 256).to(torch.uint8).view(n, 1, 1, 1).expand(n, 3, 4, 4).clone()
    return TensorDict({"id": ids, "image": image, "next": {"image": image + 1}}, [n])


def test_a_saved_buffer_loads_with_its_contents_cursor_and_priorities(tmp_path):
    source = buffer(prioritized=True)
    source.extend(transitions(80))  # wraps around: ids 64..79 overwrote the first 16
    source.update_priority(torch.tensor([3, 5]), torch.tensor([9.0, 4.0]))
    directory = tmp_path / "checkpoints" / "replay_buffer"  # a run's first checkpoint: no checkpoints/ yet
    save_replay(source, directory, frames=80)
    restored = buffer(prioritized=True)
    assert load_replay(restored, directory, frames=80).startswith("replay buffer restored: 64")
    assert torch.equal(restored[:]["id"], source[:]["id"]) and restored[:]["id"][0] == 64
    torch.testing.assert_close(restored.sampler.state_dict()["powered"], source.sampler.state_dict()["powered"])
    restored.extend(transitions(1, start=80))  # the write cursor went on where it was
    assert restored[16]["id"] == 80


def test_saving_again_replaces_the_copy_and_clears_a_half_written_one(tmp_path):
    directory = tmp_path / "replay_buffer"
    first = buffer()
    first.extend(transitions(10))
    save_replay(first, directory, frames=10)
    (tmp_path / "replay_buffer.tmp").mkdir()  # what a kill during a dump leaves
    (tmp_path / "replay_buffer.tmp" / "junk").write_text("x")
    first.extend(transitions(5, start=10))
    save_replay(first, directory, frames=15)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["replay_buffer"]
    assert json.loads((directory / "abn_meta.json").read_text()) == {"frames": 15, "transitions": 15}


def test_a_copy_from_other_frames_or_none_leaves_the_buffer_empty_and_a_broken_one_is_an_error(tmp_path):
    directory = tmp_path / "replay_buffer"
    target = buffer()
    assert "starts empty" in load_replay(target, directory, frames=10) and len(target) == 0
    source = buffer()
    source.extend(transitions(10))
    save_replay(source, directory, frames=10)
    message = load_replay(target, directory, frames=20)  # the checkpoint was written after another dump
    assert "saved at 10 frames, the checkpoint at 20" in message and len(target) == 0
    with pytest.raises(CheckpointError, match=r"cannot load the replay buffer .*train\.save_replay=false"):
        load_replay(buffer(capacity=8), directory, frames=10)  # the run's buffer_size changed


def test_the_buffer_of_a_checkpoint_file_or_run_folder_is_in_its_checkpoints_folder(tmp_path):
    assert replay_dir(tmp_path / "checkpoints" / "dqn.pt") == tmp_path / "checkpoints" / "replay_buffer"
    assert replay_dir(tmp_path) == tmp_path / "checkpoints" / "replay_buffer"
