"""Checkpoints: atomic writes (:mod:`abn_torchrl.atomic`) and safe loading (``torch.load(weights_only=True)``)."""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import torch

from abn_torchrl.atomic import TEMP_SUFFIX, write_atomic


class CheckpointError(RuntimeError):
    """A checkpoint that is missing, unreadable, of another kind, or does not fit the model."""


def save_checkpoint(path: str | Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` (tensors, state dicts and plain Python values) to ``path`` atomically."""
    return write_atomic(path, lambda f: torch.save(payload, f))


def checkpoint_path(path: str | Path, kind: str) -> Path:
    """The file a checkpoint argument names: ``path`` itself, or a run folder's ``checkpoints/<kind>.pt``."""
    path = Path(path)
    return path / "checkpoints" / f"{kind}.pt" if path.is_dir() else path


def load_checkpoint(path: str | Path, kind: str) -> dict[str, Any]:
    """Load a checkpoint written by :func:`save_checkpoint` whose ``"kind"`` is ``kind`` (``path`` as in
    :func:`checkpoint_path`)."""
    path = checkpoint_path(path, kind)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    if path.name.startswith(".") and path.name.endswith(TEMP_SUFFIX):
        raise CheckpointError(f"checkpoint {path} is the temporary file of an interrupted write, not a "
                              "checkpoint; load the file it was meant to replace")  # fmt: skip
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except (RuntimeError, pickle.UnpicklingError, EOFError, OSError, ValueError) as err:
        raise CheckpointError(f"checkpoint {path} is not a readable checkpoint ({type(err).__name__}: {err})") from None
    if not isinstance(payload, dict) or payload.get("kind") != kind:
        found = payload.get("kind") if isinstance(payload, dict) else type(payload).__name__
        raise CheckpointError(f"checkpoint {path} holds {found!r}, expected a {kind!r} checkpoint")
    return payload


def load_state(module: torch.nn.Module | torch.optim.Optimizer, state: dict, what: str, path: str | Path) -> None:
    """``module.load_state_dict(state)``, turning a mismatch into a :class:`CheckpointError`."""
    try:
        module.load_state_dict(state)
    except (RuntimeError, KeyError, ValueError) as err:
        raise CheckpointError(f"checkpoint {path}: the saved {what} does not fit this model ({err})") from None
