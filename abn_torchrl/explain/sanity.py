"""Model-parameter randomisation (Adebayo et al., 2018): a map that explains the model must change
when the model's weights are replaced by random ones."""

from __future__ import annotations

import copy

import numpy as np
import torch
from scipy.stats import rankdata
from torch import nn

from abn_torchrl.modules import ExplainedQNetwork, upsample


def reinitialised(module: nn.Module, seed: int) -> nn.Module:
    """A copy of ``module`` with every layer's parameters drawn afresh from its default init."""
    clone = copy.deepcopy(module)
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        for layer in clone.modules():
            if hasattr(layer, "reset_parameters"):
                layer.reset_parameters()
            if hasattr(layer, "reset_running_stats"):
                layer.reset_running_stats()
    return clone


def with_random_trunk(dqn: nn.Module, seed: int) -> nn.Module:
    """A copy of the DQN whose conv trunk is re-initialised (the head and sub-goal maps kept)."""
    clone = copy.deepcopy(dqn)
    clone.trunk = reinitialised(dqn.trunk, seed)
    return clone


def spearman_per_map(maps: torch.Tensor, other: torch.Tensor) -> np.ndarray:
    """Spearman rank correlation of each pair of (N, H, W) maps over their pixels, (N,); a constant
    map carries no ranking, so its correlation counts as 0."""
    if maps.shape != other.shape:
        raise ValueError(f"maps must have the same shape, got {tuple(maps.shape)} and {tuple(other.shape)}")
    a = rankdata(maps.reshape(len(maps), -1).numpy(), axis=1)
    b = rankdata(other.reshape(len(other), -1).numpy(), axis=1)
    a, b = a - a.mean(1, keepdims=True), b - b.mean(1, keepdims=True)
    norm = np.sqrt((a**2).sum(1) * (b**2).sum(1))
    return np.divide((a * b).sum(1), norm, out=np.zeros(len(a)), where=norm > 0)


def redrawn_branch_correlations(dqn: nn.Module, branch: nn.Module, trained_maps: torch.Tensor, images: torch.Tensor,
                                subgoals: torch.Tensor, seeds: list[int]) -> list[np.ndarray]:  # fmt: skip
    """Spearman rho per state between the ``trained_maps`` (the attention maps of ``branch``) and those of the branch
    re-initialised with each of ``seeds``: one list entry per draw, since one draw of a random branch is one sample
    of a wide distribution (docs/explain.md, "One re-initialisation is one draw")."""
    rhos = []
    for seed in seeds:
        with torch.no_grad():
            maps = ExplainedQNetwork(dqn, reinitialised(branch, seed)).eval()(images, subgoals)[-1]
        rhos.append(spearman_per_map(trained_maps, maps))
    return rhos


def feature_mean_maps(dqn: nn.Module, images: torch.Tensor, subgoals: torch.Tensor) -> torch.Tensor:
    """The channel mean of the DQN features an attention branch reads, upsampled like its maps: where a branch's
    map follows it, the map shows where the trunk fires, whatever the branch learned."""
    with torch.no_grad():
        return upsample(dqn.features(images, subgoals).mean(dim=-3), images.shape[-1])
