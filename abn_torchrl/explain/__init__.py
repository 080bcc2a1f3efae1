"""Explanations: attention-map figures (per-action averages, sub-goal sweeps, rollout GIFs)."""

from abn_torchrl.explain.figures import (
    input_to_rgb,
    overlay,
    save_per_action_average,
    save_rollout_gif,
    save_subgoal_sweep,
    thirds_mass,
)

__all__ = [
    "input_to_rgb",
    "overlay",
    "save_per_action_average",
    "save_rollout_gif",
    "save_subgoal_sweep",
    "thirds_mass",
]
