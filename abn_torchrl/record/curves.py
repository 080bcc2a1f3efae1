"""Learning curves from the scalars a torchrl ``CSVLogger`` wrote.

matplotlib is imported by :func:`plot_learning_curves`, not with the module: every collector worker
imports ``train_dqn``, hence this module (see :mod:`abn_torchrl.scene.topdown`).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

from abn_torchrl.atomic import save_figure, write_text_atomic


def read_csv_scalars(log_dir: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``{name: (steps, values)}`` from every ``scalars/*.csv`` under ``log_dir`` (sorted by step)."""
    scalars = {}
    for path in sorted(Path(log_dir).rglob("scalars/*.csv")):
        rows = np.loadtxt(path, delimiter=",", ndmin=2)
        if rows.size:
            order = np.argsort(rows[:, 0], kind="stable")
            scalars[path.stem] = (rows[order, 0], rows[order, 1])
    return scalars


def trim_csv_scalars(log_dir: str | Path, max_step: float, names: Iterable[str] | None = None) -> None:
    """Keep, in every ``scalars/*.csv`` under ``log_dir`` (those of the scalars in ``names``, if given),
    the complete rows up to ``max_step``.

    A resumed run calls this with its checkpoint's frame count: the rows a killed run logged after its
    last checkpoint are logged again by the resumed run, and a row cut by the kill (no newline) goes.
    Each file is rewritten atomically.
    """
    for path in sorted(Path(log_dir).rglob("scalars/*.csv")):
        if names is not None and path.stem not in names:
            continue
        text = path.read_text()
        rows = [row for row in text.splitlines(keepends=True) if row.endswith("\n") and _step(row) <= max_step]
        if "".join(rows) != text:
            write_text_atomic(path, "".join(rows))


def _step(row: str) -> float:
    try:
        return float(row.split(",", 1)[0])
    except ValueError:
        return float("inf")  # a garbled row is dropped too


def plot_learning_curves(
    scalars: dict[str, tuple[np.ndarray, np.ndarray]],
    filename: str | Path,
    names: list[str],
    title: str = "",
    x_label: str = "frames",
) -> Path | None:
    """One panel per scalar in ``names`` (those present) against ``x_label``; a light raw line and a
    smoothed one."""
    present = [name for name in names if name in scalars]
    if not present:  # e.g. a TensorBoard-only run: nothing written as CSV
        return None
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 2.2 * max(1, len(present))), dpi=120)
    axes = fig.subplots(len(present), 1, squeeze=False)
    for ax, name in zip(axes[:, 0], present, strict=True):
        steps, values = scalars[name]
        ax.plot(steps, values, color="#9bb7d4", lw=0.8)
        if len(values) >= 5:
            window = max(1, len(values) // 20)
            smooth = np.convolve(values, np.ones(window) / window, mode="valid")
            ax.plot(steps[window - 1 :], smooth, color="#1f4e79", lw=1.5)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(x_label)
    if title:
        axes[0, 0].set_title(title)
    fig.tight_layout()
    return save_figure(fig, filename)
