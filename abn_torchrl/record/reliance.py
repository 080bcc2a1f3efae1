"""The camera-reliance figure: per agent, how often clutter in view decides its action.

matplotlib is imported by :func:`save_reliance_figure`, not with the module (see :mod:`abn_torchrl.record.curves`).
"""

from __future__ import annotations

from pathlib import Path

from abn_torchrl.atomic import save_figure
from abn_torchrl.envs.evaluation import success_interval


def save_reliance_figure(results: list[dict], filename: str | Path) -> Path:
    """Horizontal bars of each result's ``camera_reliance`` share with its Wilson 95 % interval."""
    from matplotlib.figure import Figure

    rows = [r for r in results if r["camera_reliance"]["states"]]
    fig = Figure(figsize=(6.4, 0.5 * len(rows) + 1.4), dpi=130)
    ax = fig.subplots()
    for i, r in enumerate(rows):
        c = r["camera_reliance"]
        low, high = success_interval(c["changed"], c["states"])
        ax.barh(i, c["share"], color="#2a6fdb", alpha=0.8)
        ax.errorbar(c["share"], i, xerr=[[c["share"] - low], [high - c["share"]]], color="k", capsize=3, lw=1)
        ax.text(min(high + 0.02, 0.9), i, f"{c['share']:.2f} (n={c['states']})", va="center", fontsize=7)
    ax.set_yticks(range(len(rows)), [f"{r['agent']} ({r['input']})" for r in rows], fontsize=8)
    ax.set_xlim(0, 1)
    ax.invert_yaxis()
    max_distance = rows[0]["camera_reliance"]["max_distance_m"] if rows else 1.5
    ax.set_xlabel(f"share of states with clutter within {max_distance} m whose action changes without it")
    ax.set_title("Camera reliance (counterfactual render without the clutter)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, filename)
    return Path(filename)
