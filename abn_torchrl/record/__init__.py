"""Logging helpers: reading torchrl's CSV logs back and plotting learning curves."""

from abn_torchrl.record.curves import plot_learning_curves, read_csv_scalars, trim_csv_scalars

__all__ = ["plot_learning_curves", "read_csv_scalars", "trim_csv_scalars"]
