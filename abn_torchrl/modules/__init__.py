"""Networks: the navigation Q-network and its attention branch."""

from abn_torchrl.modules.attention_branch import (
    EXPLAINED_OUT_KEYS,
    MAP_VARIANTS,
    AttentionBranch,
    ExplainedQNetwork,
    attention_map,
    make_explained_policy,
    upsample,
)
from abn_torchrl.modules.q_network import IMAGE_KEY, SUBGOAL_KEY, NavQNetwork, SubgoalMaps, make_q_actor

__all__ = [
    "EXPLAINED_OUT_KEYS",
    "IMAGE_KEY",
    "MAP_VARIANTS",
    "SUBGOAL_KEY",
    "AttentionBranch",
    "ExplainedQNetwork",
    "NavQNetwork",
    "SubgoalMaps",
    "attention_map",
    "make_explained_policy",
    "make_q_actor",
    "upsample",
]
