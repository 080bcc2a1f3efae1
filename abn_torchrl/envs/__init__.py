"""Environments: the SAPIEN home navigation task as a TorchRL env."""

from abn_torchrl.envs.episodes import Episode, EpisodeSampler, World
from abn_torchrl.envs.factory import make_env
from abn_torchrl.envs.follower import SubgoalFollower, follow_episode
from abn_torchrl.envs.home_nav import ACTION_NAMES, HomeNavConfig, HomeNavEnv, Rewards

__all__ = [
    "ACTION_NAMES",
    "Episode",
    "EpisodeSampler",
    "HomeNavConfig",
    "HomeNavEnv",
    "Rewards",
    "SubgoalFollower",
    "follow_episode",
    "World",
    "make_env",
]
