"""n-step returns for collector batches that arrive from several workers in any order."""

from __future__ import annotations

from dataclasses import dataclass

from tensordict import TensorDictBase
from torchrl.envs.transforms import MultiStepTransform

TRAJ_KEY = ("collector", "traj_ids")
_LAST_STEP = {"terminated": "window_terminated", "done": "window_done"}  # gathered at the window's end


@dataclass
class _Stream:
    transform: MultiStepTransform
    last_traj: int
    ended: bool  # the stream's last frame ended its episode


class WorkerMultiStep:
    """torchrl's :class:`~torchrl.envs.transforms.MultiStepTransform`, once per worker stream.

    ``MultiStepTransform`` holds back the last ``n_steps`` frames of a batch and joins them to the
    next batch, so it assumes consecutive batches continue one another. An async collector hands
    out batches of its workers in arrival order, so each batch is routed to the stream whose last
    trajectory id it continues (``("collector", "traj_ids")``, unique across a multi-process
    collector's workers). A batch that starts a new episode may join any stream whose last frame
    ended one: n-step windows stop at a ``done``, so nothing leaks across episodes.

    It also fixes the terminal flag: ``MultiStepTransform`` keeps ``("next", "terminated")`` of a
    window's first step, so a window that ends in a crash would bootstrap from the terminal
    observation. Here ``("next", "terminated")`` and ``("next", "done")`` are those of the window's
    last step. ``steps_to_next_obs`` (read by torchrl's TD(0) estimator as the discount's exponent)
    is added to every frame.

    Args:
        n_steps: frames summed per return (1: the batch is returned as it is).
        gamma: discount of the summed rewards.
    """

    def __init__(self, n_steps: int, gamma: float) -> None:
        if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 1:
            raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
        self.n_steps, self.gamma = n_steps, gamma
        self.streams: list[_Stream] = []

    def __call__(self, batch: TensorDictBase) -> TensorDictBase | None:
        """The n-step transitions ready from ``batch``, a time-ordered (T,) piece of one worker's
        stream; ``None`` while a new stream holds back its first frames."""
        if self.n_steps == 1:
            return batch
        if batch.ndim != 1:
            raise ValueError(f"WorkerMultiStep takes one worker's (T,) batch, got batch size {tuple(batch.shape)}")
        traj = batch[TRAJ_KEY]
        ended = bool(batch["next", "done"][-1])
        stream = self._stream_for(int(traj[0]))
        batch = batch.clone(False)
        for key, copy in _LAST_STEP.items():
            batch["next", copy] = batch["next", key].clone()
        out = stream.transform.inv(batch)
        stream.last_traj, stream.ended = int(traj[-1]), ended
        if out is None:
            return None
        for key, copy in _LAST_STEP.items():
            out["next", key] = out["next"].pop(copy)
        return out

    def _stream_for(self, first_traj: int) -> _Stream:
        for stream in self.streams:
            if stream.last_traj == first_traj and not stream.ended:
                return stream
        for stream in self.streams:
            if stream.ended:
                return stream
        stream = _Stream(MultiStepTransform(self.n_steps, self.gamma), last_traj=-1, ended=True)
        self.streams.append(stream)
        return stream


def split_streams(batch: TensorDictBase) -> list[TensorDictBase]:
    """A collector batch as per-worker time-ordered pieces: the rows of a (workers, T) batch, or a
    (T,) batch as it is."""
    if batch.ndim == 1:
        return [batch]
    return list(batch.reshape(-1, batch.shape[-1]).unbind(0))
