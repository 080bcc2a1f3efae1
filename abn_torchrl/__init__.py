"""abn-torchrl: a TorchRL DQN that navigates a SAPIEN home and explains its decisions with an attention branch.

Importing the package registers the simulator with Gymnasium as ``abn_torchrl/HomeNav-v0``
(:class:`~abn_torchrl.envs.gym_env.HomeNavGymEnv`, imported only when an env is made), and the config
groups' schemas with Hydra's ConfigStore (:mod:`abn_torchrl.schemas`), which ``conf/`` composes with.
"""

import gymnasium

import abn_torchrl.schemas  # noqa: F401  (registers the schemas)

gymnasium.register("abn_torchrl/HomeNav-v0", entry_point="abn_torchrl.envs.gym_env:HomeNavGymEnv")
