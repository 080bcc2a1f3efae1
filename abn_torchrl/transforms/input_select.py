"""Turn the configured input type into the one float image the network reads."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform

INPUT_TYPES = ("rgb", "depth", "semantic", "blind")
INPUT_CHANNELS = {"rgb": 3, "depth": 1, "semantic": 3, "blind": 1}  # of one frame of the network image
BLIND_KEY = "subgoal"  # what a blind input reads: only its batch shape, the image is constant


class SelectInput(Transform):
    """Write the network image ``out_key`` (float32, (..., C, H, W), in [0, 1]) from one input type.

    ``rgb`` uint8 (H, W, 3) is scaled to [0, 1] channels-first; ``depth`` (1, H, W) metres is divided
    by ``max_depth`` and clipped; ``semantic`` reads ``semantic_key``, the 3-channel image of
    :class:`~abn_torchrl.transforms.SegmentationToImage` (which must run first). ``blind`` is the
    camera-less baseline (Habitat's blind agent): a constant zero image (1, ``image_size``,
    ``image_size``), so the network sees only the sub-goal; the env then renders no camera.

    Args:
        input_type: ``"rgb"``, ``"depth"``, ``"semantic"`` or ``"blind"``.
        max_depth: depth (m) mapped to 1.
        semantic_key: where the segmentation image is.
        out_key: the network image written.
        image_size: side of the blind input's image.
    """

    def __init__(
        self,
        input_type: str,
        max_depth: float = 5.0,
        semantic_key: str = "semantic_image",
        out_key: str = "image",
        image_size: int = 64,
    ) -> None:
        if input_type not in INPUT_TYPES:
            raise ValueError(f"input type must be one of {INPUT_TYPES}, got {input_type!r}")
        if not max_depth > 0:
            raise ValueError(f"max_depth must be positive, got {max_depth}")
        in_key = {"rgb": "rgb", "depth": "depth", "semantic": semantic_key, "blind": BLIND_KEY}[input_type]
        super().__init__(in_keys=[in_key], out_keys=[out_key])
        self.input_type = input_type
        self.max_depth = max_depth
        self.image_size = image_size

    @property
    def channels(self) -> int:
        return INPUT_CHANNELS[self.input_type]

    def _apply_transform(self, image: torch.Tensor) -> torch.Tensor:
        if self.input_type == "blind":
            return image.new_zeros((*image.shape[:-1], 1, self.image_size, self.image_size))
        if self.input_type == "rgb":
            return image.movedim(-1, -3).to(torch.float32) / 255.0
        if self.input_type == "depth":
            return (image / self.max_depth).clamp(0.0, 1.0)
        return image.to(torch.float32)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        in_key = self.in_keys[0]
        if in_key not in observation_spec.keys(True):
            raise KeyError(f"SelectInput({self.input_type!r}) needs {in_key!r} in the observations")
        in_spec = observation_spec[in_key]
        shape = in_spec.shape
        if self.input_type == "blind":
            shape = (*shape[:-1], 1, self.image_size, self.image_size)
        if self.input_type == "rgb":
            shape = (*shape[:-3], shape[-1], shape[-3], shape[-2])
        observation_spec[self.out_keys[0]] = Bounded(0.0, 1.0, shape=shape, dtype=torch.float32, device=in_spec.device)
        return observation_spec
