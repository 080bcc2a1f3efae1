"""Networks: the navigation Q-network (alone or as an ensemble), its attention branch, and the SegNet."""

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
from abn_torchrl.modules.q_ensemble import QEnsemble
from abn_torchrl.modules.q_network import (
    IMAGE_KEY,
    RECURRENT_STATE_KEY,
    REPLAYED_HIDDEN_OUT_KEY,
    SUBGOAL_KEY,
    NavQNetwork,
    SubgoalMaps,
    carry_recurrent_state,
    make_q_actor,
    recurrent_state_transforms,
)
from abn_torchrl.modules.segnet import SegNet

__all__ = [
    "EXPLAINED_OUT_KEYS",
    "IMAGE_KEY",
    "MAP_VARIANTS",
    "RECURRENT_STATE_KEY",
    "REPLAYED_HIDDEN_OUT_KEY",
    "SUBGOAL_KEY",
    "AttentionBranch",
    "ExplainedQNetwork",
    "NavQNetwork",
    "QEnsemble",
    "SegNet",
    "SharedConvExplainedQNetwork",
    "SubgoalMaps",
    "attention_map",
    "carry_recurrent_state",
    "make_explained_policy",
    "make_q_actor",
    "recurrent_state_transforms",
    "upsample",
]
