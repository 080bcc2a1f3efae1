"""The action a scripted teacher would take in every state the agent visits: DAgger's expert labels."""

from __future__ import annotations

from collections.abc import Callable

import torch
from tensordict import TensorDictBase
from torchrl.data import Composite
from torchrl.envs import EnvBase
from torchrl.envs.transforms import Transform


class TeacherLabel(Transform):
    """Write ``out_key``: the action of the teacher that ``make_teacher(env)`` builds (an object whose ``act()``
    gives its action in the env's current state, e.g. :class:`~abn_torchrl.envs.follower.GeodesicTeacher`),
    at every reset and step, whoever drives. The agent's own states get the teacher's answer (Ross et al.
    2011), so a loss on it covers the states a learner drives into, which demonstrations never show. The
    teacher is built on first use from the env below this transform, so the transform can be appended to
    an env built in a collector worker.

    Args:
        make_teacher: builds the teacher for an env.
        out_key: the label written, specified as the env's action.
    """

    def __init__(self, make_teacher: Callable[[EnvBase], object], out_key: str = "teacher_action") -> None:
        super().__init__(in_keys=[], out_keys=[out_key])
        self.make_teacher = make_teacher
        self._teacher = None

    def _label(self, tensordict: TensorDictBase) -> TensorDictBase:
        if self._teacher is None:
            self._teacher = self.make_teacher(self.parent)
        return tensordict.set(self.out_keys[0], torch.tensor(self._teacher.act(), dtype=torch.int64))

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict  # set by _step and _reset

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        return tensordict  # a re-transformed observation keeps the label of its state

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        return self._label(next_tensordict)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._label(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        observation_spec[self.out_keys[0]] = self.parent.action_spec.clone()  # a label is an action
        return observation_spec
