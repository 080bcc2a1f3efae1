"""HomeNavGymEnv: the home navigation task as a Gymnasium env (registered as ``abn_torchrl/HomeNav-v0``).

matplotlib is imported by :meth:`HomeNavGymEnv.render`, not with the module (see :mod:`abn_torchrl.scene.topdown`).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from abn_torchrl.envs.core import HomeNavConfig, HomeNavCore
from abn_torchrl.envs.specs import observation_fields
from abn_torchrl.scene.topdown import draw_layout


class HomeNavGymEnv(gym.Env):
    """A Gymnasium adapter over :class:`~abn_torchrl.envs.core.HomeNavCore`, with the options,
    observations and episodes of :class:`~abn_torchrl.envs.HomeNavEnv`.

    Actions: ``Discrete(3)`` (0 forward, 1 turn left, 2 turn right). Observations: a ``Dict`` of
    ``Box`` spaces built from :func:`~abn_torchrl.envs.specs.observation_fields`, the table
    ``HomeNavEnv``'s observation spec is built from (the vectors are bounded by the rooms). ``reset(seed=s)``
    restarts the episode stream as ``HomeNavEnv.set_seed(s)`` does, so both give the same episodes.
    ``render_mode="rgb_array"``: :meth:`render` returns a top-down map of the room with the path,
    the sub-goals (current one circled), the goal, the trajectory so far and the robot.

    Args:
        layout, sensors, image_size, appearance, max_steps, **kwargs: as for ``HomeNavEnv``.
        render_mode: ``None`` or ``"rgb_array"``.

    Examples:
        >>> import abn_torchrl, gymnasium
        >>> env = gymnasium.make("abn_torchrl/HomeNav-v0", image_size=32)
        >>> obs, info = env.reset(seed=0)
        >>> obs["semantic"].shape
        (32, 32)
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        layout: str | list[str] | tuple[str, ...] = "living_room",
        sensors: tuple[str, ...] = ("semantic",),
        image_size: int = 64,
        appearance: str = "sim",
        max_steps: int = 500,
        render_mode: str | None = None,
        **kwargs,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.config = HomeNavConfig.from_options(
            "HomeNavGymEnv",
            layout=layout,
            sensors=sensors,
            image_size=image_size,
            appearance=appearance,
            max_steps=max_steps,
            **kwargs,
        )
        self.core = HomeNavCore(self.config)
        self.render_mode = render_mode
        self.action_space = spaces.Discrete(3)
        self.observation_space = self._observation_space()
        self._trajectory: list[tuple[float, float, float]] = []

    def _observation_space(self) -> spaces.Dict:
        fields = observation_fields(self.config, self.core.layouts)
        return spaces.Dict({key: spaces.Box(np.full(f.shape, f.low, f.dtype), np.full(f.shape, f.high, f.dtype),
                                            dtype=f.dtype) for key, f in fields.items()})  # fmt: skip

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """The next episode of the stream; ``seed`` restarts the stream first (Gymnasium semantics)."""
        super().reset(seed=seed)  # seeds self.np_random, as Gymnasium expects; episodes come from the core
        if seed is not None:
            self.core.seed(seed)
        out = self.core.reset()
        self._trajectory = [self.core.pose]
        return self._observation(out), {}

    def step(self, action: int) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        if not self.action_space.contains(action):
            raise ValueError(f"action must be 0 (forward), 1 (turn left) or 2 (turn right), got {action!r}")
        out = self.core.step(int(action))
        self._trajectory.append(self.core.pose)
        terminated, truncated = bool(out["terminated"][0]), bool(out["truncated"][0])
        return self._observation(out), float(out["reward"][0]), terminated, truncated, {}

    def _observation(self, out: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {key: out[key] for key in self.observation_space}

    def render(self) -> np.ndarray | None:
        """The top-down map as uint8 (H, W, 3) in ``"rgb_array"`` mode; ``None`` without a render mode."""
        if self.render_mode is None:
            gym.logger.warn("render() without a render_mode: pass render_mode='rgb_array' to make().")
            return None
        episode = self.core.episode
        if episode is None:
            raise RuntimeError("call reset() before render()")
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.patches import Circle

        cfg = self.config
        fig = Figure(figsize=(6.4, 4.8), dpi=60)
        canvas = FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        draw_layout(
            ax,
            self.core.layout_now,
            cfg.robot_height,
            goal=episode.goal,
            path=episode.path,
            subgoals=episode.subgoals,
            trajectory=np.array(self._trajectory),
            robot_radius=cfg.robot_radius,
            walks=episode.walks,
        )
        x, y, yaw = self.core.pose
        ax.add_patch(Circle((x, y), cfg.robot_radius, fill=False, color="#1b9e3e", lw=1.5, zorder=7))
        ax.arrow(x, y, 0.35 * math.cos(yaw), 0.35 * math.sin(yaw), width=0.02, color="#1b9e3e", zorder=7)
        ax.plot(*episode.subgoals[self.core.subgoal_index], "o", ms=9, mfc="none", mec="#d62728", zorder=7)
        fig.tight_layout()
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()
