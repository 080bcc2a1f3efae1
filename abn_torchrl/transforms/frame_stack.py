"""The last frames as one image: the Atari DQN's frame stack, kept in the observation itself."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform

from abn_torchrl.transforms.input_select import INPUT_CHANNELS


def newest_frame(images, input_type: str):
    """The newest frame (..., C, H, W) of network images (..., K * C, H, W), a tensor or an array (K = 1: itself)."""
    return images[..., -INPUT_CHANNELS[input_type] :, :, :]


class FrameStack(Transform):
    """Write ``out_key``: the last ``frames`` images ``in_key`` (C, H, W) concatenated along channels,
    oldest first and the newest in the last C channels; after a reset the first frame fills every slot
    (torchrl's ``CatFrames`` with ``padding="same"``).

    Unlike ``CatFrames`` it holds no buffer: a step reads the previous stack from the step's input
    tensordict, as :class:`~abn_torchrl.transforms.PreviousAction` reads the previous actions. So a
    re-transformed observation (:meth:`forward`, e.g. a counterfactual render of the current pose) keeps
    the frames it remembers and replaces only the newest one with the new render.

    Args:
        frames: how many frames (at least 2).
        in_key: the single frame, written by :class:`~abn_torchrl.transforms.SelectInput`.
        out_key: the stack the network reads.
    """

    def __init__(self, frames: int, in_key: str = "frame", out_key: str = "image") -> None:
        if frames < 2:
            raise ValueError(f"a frame stack needs at least 2 frames, got {frames}")
        super().__init__(in_keys=[in_key], out_keys=[out_key])
        self.frames = frames

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        return next_tensordict  # set by _step, _reset and forward

    def forward(self, tensordict: TensorDictBase) -> TensorDictBase:
        frame = tensordict.get(self.in_keys[0])
        older = tensordict.get(self.out_keys[0])[..., : -frame.shape[-3], :, :]
        return tensordict.set(self.out_keys[0], torch.cat([older, frame], dim=-3))

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        frame = next_tensordict.get(self.in_keys[0])
        older = tensordict.get(self.out_keys[0])[..., frame.shape[-3] :, :, :]
        return next_tensordict.set(self.out_keys[0], torch.cat([older, frame], dim=-3))

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        frame = tensordict_reset.get(self.in_keys[0])
        return tensordict_reset.set(self.out_keys[0], torch.cat([frame] * self.frames, dim=-3))

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        spec = observation_spec[self.in_keys[0]]
        channels, *size = spec.shape[-3:]
        shape = (*spec.shape[:-3], channels * self.frames, *size)
        observation_spec[self.out_keys[0]] = Bounded(0.0, 1.0, shape=shape, dtype=spec.dtype, device=spec.device)
        return observation_spec
