"""Atomic file writes: every result file (checkpoint, JSON, markdown, PNG, GIF) goes through here.

A file is written into a temporary ``.<name>.<random>.tmp`` in the same folder, synced, then renamed
over the target, so a kill never leaves half a file behind: the target is the previous complete
file or the new one.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, BinaryIO

TEMP_SUFFIX = ".tmp"  # write_atomic's temporary files: ".<name>.<random>.tmp" next to the target


def write_atomic(path: str | Path, write: Callable[[BinaryIO], None]) -> Path:
    """Create ``path`` with ``write(file)`` atomically: into a temporary file in the same folder,
    synced, then renamed over ``path``, so a kill never leaves half a file behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=TEMP_SUFFIX)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes the file private; results are ordinary data
        os.replace(tmp, path)
        directory = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(directory)  # make the rename itself durable
        finally:
            os.close(directory)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write a result file (JSON, markdown, YAML) atomically; see :func:`write_atomic`."""
    return write_atomic(path, lambda f: f.write(text.encode()))


def copy_atomic(source: str | Path, path: str | Path) -> Path:
    """Copy ``source`` to ``path`` atomically; see :func:`write_atomic`."""
    return write_atomic(path, lambda f: f.write(Path(source).read_bytes()))


def save_figure(fig: Any, path: str | Path, **savefig_kwargs: Any) -> Path:
    """``fig.savefig`` (a matplotlib figure) to ``path`` atomically, in the format its suffix names."""
    path = Path(path)
    file_format = path.suffix.removeprefix(".") or "png"
    return write_atomic(path, lambda f: fig.savefig(f, format=file_format, **savefig_kwargs))
