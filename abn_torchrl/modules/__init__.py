"""Networks: the navigation Q-network."""

from abn_torchrl.modules.q_network import IMAGE_KEY, SUBGOAL_KEY, NavQNetwork, SubgoalMaps, make_q_actor

__all__ = ["IMAGE_KEY", "SUBGOAL_KEY", "NavQNetwork", "SubgoalMaps", "make_q_actor"]
