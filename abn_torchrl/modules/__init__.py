"""Networks: the navigation Q-network, its attention branch, and the SegNet."""

from abn_torchrl.modules.attention_branch import (
    EXPLAINED_OUT_KEYS,
    MAP_VARIANTS,
    AttentionBranch,
    ExplainedQNetwork,
    SharedConvExplainedQNetwork,
    attention_map,
    make_explained_policy,
    upsample,
)
from abn_torchrl.modules.q_network import IMAGE_KEY, SUBGOAL_KEY, NavQNetwork, SubgoalMaps, make_q_actor
from abn_torchrl.modules.segnet import SegNet

__all__ = [
    "EXPLAINED_OUT_KEYS",
    "IMAGE_KEY",
    "MAP_VARIANTS",
    "SUBGOAL_KEY",
    "AttentionBranch",
    "ExplainedQNetwork",
    "NavQNetwork",
    "SegNet",
    "SharedConvExplainedQNetwork",
    "SubgoalMaps",
    "attention_map",
    "make_explained_policy",
    "make_q_actor",
    "upsample",
]
