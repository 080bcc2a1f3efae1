"""A training episode that ends when the robot stays in one place: the stall costs what a crash costs."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase

from abn_torchrl.transforms.stall_meter import StallMeter


class StallTermination(StallMeter):
    """End the episode (``terminated`` and ``done`` set, ``penalty`` added to ``reward``) on the step at which
    the robot has stayed ``limit`` steps within ``radius`` m of where its stay began (the count of
    :class:`StallMeter`, under its own keys).

    Without it a greedy stall costs little: with a step cost c and discount gamma, turning in place until the
    time limit is worth about c / (1 - gamma) (-5 with the clutter recipe's -0.05 and 0.99), a third of a
    crash (-15), so a DQN unsure of its way ahead can learn that turning is the safe choice and time out
    (docs/dqn.md, "How the episodes end"). A training-only rule: evaluation keeps the paper's episodes.

    Args:
        limit: steps in one place that end the episode.
        penalty: added to the reward of that step (e.g. the crash reward).
        radius: the distance (m) from the stay's start that ends the stay.
    """

    def __init__(self, limit: int, penalty: float, radius: float = 0.5) -> None:
        super().__init__(limit, radius, out_key="stay", anchor_key="stay_anchor")
        self.penalty = float(penalty)

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        next_tensordict = super()._step(tensordict, next_tensordict)
        stalled = next_tensordict.get(self.out_keys[0]) >= 1.0
        reward = next_tensordict.get("reward")
        next_tensordict.set("reward", torch.where(stalled, reward + self.penalty, reward))
        for key in ("terminated", "done"):
            next_tensordict.set(key, next_tensordict.get(key) | stalled)
        next_tensordict.set("truncated", next_tensordict.get("truncated") & ~stalled)
        return next_tensordict


def ended_by_stall(next_tensordict: TensorDictBase) -> torch.Tensor:
    """Which finished steps the stall rule ended: terminated without a collision or the goal (the env's own
    two ways to terminate)."""
    terminated, collision, success = (next_tensordict.get(key) for key in ("terminated", "collision", "success"))
    return terminated & ~collision & ~success
