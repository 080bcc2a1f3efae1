"""Environments: the SAPIEN home navigation task as a TorchRL env and as a Gymnasium env."""

from abn_torchrl.envs.clutter import ClutterConfig
from abn_torchrl.envs.core import ACTION_NAMES, HomeNavConfig, HomeNavCore, Rewards
from abn_torchrl.envs.episodes import Episode, EpisodeSampler, World
from abn_torchrl.envs.factory import make_env
from abn_torchrl.envs.follower import SubgoalFollower, follow_episode
from abn_torchrl.envs.gym_env import HomeNavGymEnv
from abn_torchrl.envs.home_nav import HomeNavEnv

__all__ = [
    "ACTION_NAMES",
    "ClutterConfig",
    "Episode",
    "EpisodeSampler",
    "HomeNavConfig",
    "HomeNavCore",
    "HomeNavEnv",
    "HomeNavGymEnv",
    "Rewards",
    "SubgoalFollower",
    "follow_episode",
    "World",
    "make_env",
]
