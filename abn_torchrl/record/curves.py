"""Learning curves from the scalars a torchrl ``CSVLogger`` wrote."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv_scalars(log_dir: str | Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """``{name: (steps, values)}`` from every ``scalars/*.csv`` under ``log_dir`` (sorted by step)."""
    scalars = {}
    for path in sorted(Path(log_dir).rglob("scalars/*.csv")):
        rows = np.loadtxt(path, delimiter=",", ndmin=2)
        if rows.size:
            order = np.argsort(rows[:, 0], kind="stable")
            scalars[path.stem] = (rows[order, 0], rows[order, 1])
    return scalars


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
    fig, axes = plt.subplots(len(present), 1, figsize=(7, 2.2 * max(1, len(present))), dpi=120, squeeze=False)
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
    filename = Path(filename)
    filename.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(filename)
    plt.close(fig)
    return filename
