"""Explanations of the DQN's decisions.

- :mod:`~abn_torchrl.explain.figures`: attention-map figures (per-action averages, sub-goal sweeps, rollout
  GIFs), re-exported here;
- :mod:`~abn_torchrl.explain.saliency`, :mod:`~abn_torchrl.explain.visual_backprop`: the saliency methods
  (the attention map and its baselines);
- :mod:`~abn_torchrl.explain.metrics`: deletion / insertion curves and their AUC;
- :mod:`~abn_torchrl.explain.statistics`: episode-bootstrap intervals and paired tests;
- :mod:`~abn_torchrl.explain.sanity`: the model-randomisation sanity check's models and rank correlation;
- :mod:`~abn_torchrl.explain.ground_truth`: decisive clutter items from counterfactual renders, the
  pointing game and the mass ratio;
- :mod:`~abn_torchrl.explain.paper_figures`: the paper's Fig. 4 and 5 as numbers;
- :mod:`~abn_torchrl.explain.quality`, :mod:`~abn_torchrl.explain.quality_figures`: the explanation-quality
  study (scores, statistics over runs, tables) and its figures; ``python -m abn_torchrl.explain`` runs it.
"""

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
