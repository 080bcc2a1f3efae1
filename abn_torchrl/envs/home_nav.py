"""HomeNavEnv: a wheeled robot with a front camera navigating a SAPIEN home along RRT* sub-goals."""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.data.utils import numpy_to_torch_dtype_dict
from torchrl.envs import EnvBase

from abn_torchrl.envs.core import HomeNavConfig, HomeNavCore, Rewards
from abn_torchrl.envs.episodes import Episode
from abn_torchrl.envs.specs import Field, observation_fields
from abn_torchrl.scene.layout import Layout
from abn_torchrl.scene.renderer import HomeRenderer

__all__ = ["HomeNavConfig", "HomeNavEnv", "Rewards"]


class HomeNavEnv(EnvBase):
    """Navigate a home to a goal through the sub-goals of an RRT* path, seeing only the front camera.

    A TorchRL adapter over :class:`~abn_torchrl.envs.core.HomeNavCore` (``env.core``), which does
    the stepping. Actions (``Categorical(3)`` under ``"action"``): 0 forward by ``forward_step``,
    1 turn left, 2 turn right by ``turn_deg``. A forward step whose swept footprint would touch
    furniture or a wall is a crash: the robot stays, ``collision`` is set and the episode
    terminates. Reaching the current sub-goal gives ``rewards.goal`` and advances to the next;
    coming within ``goal_radius`` of the final goal is ``success``.

    Observations (only the requested sensors are rendered): ``rgb`` uint8 (H, W, 3), ``depth``
    float32 (1, H, W) in metres, ``semantic`` uint8 (H, W) (0 floor, 1 wall, 2 furniture),
    ``subgoal`` (angle rad, positive left; distance m), ``pose`` (x, y, yaw), ``collision``,
    ``success`` and ``goal_distance``; their specs are built from
    :func:`~abn_torchrl.envs.specs.observation_fields`, as ``HomeNavGymEnv``'s spaces are.

    Args:
        layout: a layout name, a YAML path, or a list of them (one is drawn per episode).
        sensors: the cameras to render, any of ``"rgb"``, ``"depth"``, ``"semantic"``.
        image_size: side of the square images.
        appearance: ``"sim"`` (training) or ``"real"`` (held-out look).
        max_steps: truncation horizon.
        seed: seed of the episode stream (``set_seed`` reseeds it).
        **kwargs: any other field of :class:`HomeNavConfig`.

    Examples:
        >>> env = HomeNavEnv("living_room", sensors=("semantic",), image_size=64)
        >>> td = env.rollout(10)
        >>> td["next", "semantic"].shape
        torch.Size([10, 64, 64])
    """

    def __init__(
        self,
        layout: str | list[str] | tuple[str, ...] = "living_room",
        sensors: tuple[str, ...] = ("semantic",),
        image_size: int = 64,
        appearance: str = "sim",
        max_steps: int = 500,
        seed: int | None = None,
        **kwargs,
    ) -> None:
        self.config = HomeNavConfig.from_options(
            "HomeNavEnv",
            layout=layout,
            sensors=sensors,
            image_size=image_size,
            appearance=appearance,
            max_steps=max_steps,
            **kwargs,
        )
        super().__init__(device="cpu", batch_size=torch.Size([]))
        self.core = HomeNavCore(self.config, seed)
        self._make_specs()

    def _make_specs(self) -> None:
        fields = observation_fields(self.config, self.core.layouts)
        self.observation_spec = Composite({key: _spec(field) for key, field in fields.items()})
        self.action_spec = Categorical(3)
        self.reward_spec = Unbounded(shape=(1,), dtype=torch.float32)
        flag = Categorical(2, shape=(1,), dtype=torch.bool)
        self.full_done_spec = Composite(done=flag.clone(), terminated=flag.clone(), truncated=flag.clone())

    def _set_seed(self, seed: int | None) -> None:
        self.core.seed(seed)

    @property
    def layouts(self) -> list[Layout]:
        return self.core.layouts

    @property
    def renderer(self) -> HomeRenderer:
        return self.core.renderer

    @property
    def episode(self) -> Episode | None:
        return self.core.episode

    @property
    def pose(self) -> tuple[float, float, float]:
        return self.core.pose

    def is_free(self, x: float, y: float) -> bool:
        """Whether the robot footprint centred at (x, y) touches no furniture or wall."""
        return self.core.is_free(x, y)

    def subgoal(self) -> tuple[float, float]:
        """The current sub-goal as (angle relative to the heading, positive left; distance)."""
        return self.core.subgoal()

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        out = self.core.reset()
        del out["reward"]
        return _tensordict(out)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        return _tensordict(self.core.step(self._parse_action(tensordict.get("action"))))

    def _parse_action(self, action: torch.Tensor | None) -> int:
        if action is None:
            raise KeyError("the input tensordict has no 'action' entry")
        if action.numel() != 1:
            raise ValueError(f"action must be a single integer in {{0, 1, 2}}, got shape {tuple(action.shape)}")
        if action.is_floating_point() or action.dtype == torch.bool:
            raise ValueError(f"action must be an integer tensor, got dtype {action.dtype}")
        return int(action.reshape(()))


def _spec(field: Field) -> Bounded | Categorical:
    """A flag is ``Categorical(2)`` of bool; everything else is ``Bounded`` by the field's bounds."""
    if field.dtype is np.bool_:
        return Categorical(2, shape=field.shape, dtype=torch.bool)
    dtype = numpy_to_torch_dtype_dict[np.dtype(field.dtype)]
    low, high = (torch.tensor(bound, dtype=dtype) for bound in (field.low, field.high))
    return Bounded(low, high, shape=field.shape, dtype=dtype)


def _tensordict(out: dict) -> TensorDict:
    """The core's numpy output as a tensordict sharing its memory."""
    return TensorDict({key: torch.from_numpy(array) for key, array in out.items()}, batch_size=[])
