"""The replay buffer on disk beside a resumable ``dqn.pt``, so that a resumed run replays what it had stored."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from torchrl.data import ReplayBuffer

from abn_torchrl.checkpoint import CheckpointError

META = "abn_meta.json"


def replay_dir(checkpoint: str | Path) -> Path:
    """Where the buffer of a checkpoint argument (a ``dqn.pt`` file or a run folder) lives."""
    checkpoint = Path(checkpoint)
    folder = checkpoint.parent if checkpoint.suffix == ".pt" else checkpoint / "checkpoints"
    return folder / "replay_buffer"


def transitions(buffer: ReplayBuffer) -> int:
    """How many transitions ``buffer`` holds: one per stored item, or a recurrent network's sequence length."""
    return len(buffer) * buffer.storage[0].numel() if len(buffer) else 0


def save_replay(buffer: ReplayBuffer, directory: Path, frames: int) -> None:
    """Dump ``buffer`` (storage, sampler, writer: torchrl's ``dumps``) to ``directory``, marked with the run's
    ``frames``. Written beside and then swapped in, so a kill leaves the previous buffer or the new one."""
    staging, previous = directory.with_name(f"{directory.name}.tmp"), directory.with_name(f"{directory.name}.old")
    for stale in (staging, previous):
        shutil.rmtree(stale, ignore_errors=True)
    directory.parent.mkdir(parents=True, exist_ok=True)
    buffer.dumps(staging)
    (staging / META).write_text(json.dumps({"frames": frames, "transitions": transitions(buffer)}))
    if directory.exists():
        directory.rename(previous)
    staging.rename(directory)
    shutil.rmtree(previous, ignore_errors=True)


def load_replay(buffer: ReplayBuffer, directory: Path, frames: int) -> str:
    """Fill ``buffer`` from ``directory`` if it was saved at ``frames`` (the checkpoint's); what happened, in a
    sentence. A buffer that was saved but does not load is a :class:`CheckpointError`."""
    meta = directory / META
    if not meta.is_file():
        return f"no replay buffer in {directory}: the replay buffer starts empty"
    saved = json.loads(meta.read_text())
    if saved["frames"] != frames:
        return (f"the replay buffer in {directory} was saved at {saved['frames']} frames, the checkpoint at {frames}: "
                "the replay buffer starts empty")  # fmt: skip
    try:
        buffer.loads(directory)
    except Exception as err:  # torchrl raises whatever its storage meets (shapes, capacity, missing files)
        raise CheckpointError(f"cannot load the replay buffer in {directory} ({type(err).__name__}: {err}); resume "
                              "with train.save_replay=false to start with an empty one") from err  # fmt: skip
    return f"replay buffer restored: {transitions(buffer)} transitions from {directory}"
