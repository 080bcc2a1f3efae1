"""Logging helpers and result figures: torchrl's CSV logs, learning curves, camera reliance, the run page."""

from abn_torchrl.record.curves import plot_learning_curves, read_csv_scalars, trim_csv_scalars
from abn_torchrl.record.reliance import save_reliance_figure
from abn_torchrl.record.run_page import write_run_page

__all__ = ["plot_learning_curves", "read_csv_scalars", "save_reliance_figure", "trim_csv_scalars", "write_run_page"]
