"""abn-torchrl: a TorchRL DQN that navigates a SAPIEN home and explains its decisions with an attention branch.

Importing the package registers the simulator with Gymnasium as ``abn_torchrl/HomeNav-v0``
(:class:`~abn_torchrl.envs.gym_env.HomeNavGymEnv`, imported only when an env is made).
"""

import gymnasium

gymnasium.register("abn_torchrl/HomeNav-v0", entry_point="abn_torchrl.envs.gym_env:HomeNavGymEnv")
