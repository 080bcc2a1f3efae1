"""Losses: the attention-branch distillation loss and DQfD's large-margin loss on demonstrations (the DQN's TD
loss is torchrl's DQNLoss)."""

from abn_torchrl.objectives.attention_branch import AttentionBranchLoss
from abn_torchrl.objectives.large_margin import LargeMarginLoss

__all__ = ["AttentionBranchLoss", "LargeMarginLoss"]
