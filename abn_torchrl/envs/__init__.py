"""Environments: the SAPIEN home navigation task as a TorchRL env and as a Gymnasium env."""

from abn_torchrl.envs.clutter import ClutterConfig
from abn_torchrl.envs.core import ACTION_NAMES, HomeNavConfig, HomeNavCore, Rewards
from abn_torchrl.envs.episodes import Episode, EpisodeSampler, World
from abn_torchrl.envs.factory import make_env
from abn_torchrl.envs.follower import (
    BASELINE_INPUTS,
    BASELINES,
    GeodesicTeacher,
    OccupancyReplanner,
    OracleFollower,
    Replanner,
    SubgoalFollower,
    baseline_policy,
    follow_episode,
)
from abn_torchrl.envs.gym_env import HomeNavGymEnv
from abn_torchrl.envs.home_nav import HomeNavEnv

__all__ = [
    "ACTION_NAMES",
    "BASELINE_INPUTS",
    "BASELINES",
    "ClutterConfig",
    "Episode",
    "EpisodeSampler",
    "GeodesicTeacher",
    "HomeNavConfig",
    "HomeNavCore",
    "HomeNavEnv",
    "HomeNavGymEnv",
    "OccupancyReplanner",
    "OracleFollower",
    "Replanner",
    "Rewards",
    "SubgoalFollower",
    "baseline_policy",
    "follow_episode",
    "World",
    "make_env",
]
