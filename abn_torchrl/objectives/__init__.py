"""Losses: the attention-branch distillation loss (the DQN uses torchrl's DQNLoss)."""

from abn_torchrl.objectives.attention_branch import AttentionBranchLoss

__all__ = ["AttentionBranchLoss"]
