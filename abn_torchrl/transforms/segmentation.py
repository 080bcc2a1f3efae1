"""Class-id map to a 3-channel network image: one-hot, or one flat colour per class."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform

from abn_torchrl.scene.renderer import SEMANTIC_CLASSES, SEMANTIC_PALETTE

# floor, wall, furniture: one flat colour per class, as the paper's simulator paints them
CLASS_COLORS = torch.from_numpy(SEMANTIC_PALETTE / 255.0).float()
ENCODINGS = ("onehot", "color")


def class_image(class_name: str, shape: tuple[int, ...], encoding: str = "onehot") -> torch.Tensor:
    """The network image (*shape[:-2], 3, H, W) of a view showing only ``class_name`` (e.g. all floor)."""
    ids = torch.full(shape, SEMANTIC_CLASSES.index(class_name), dtype=torch.uint8)
    return SegmentationToImage(encoding)._apply_transform(ids)


class SegmentationToImage(Transform):
    """``semantic`` uint8 (..., H, W) -> float32 (..., 3, H, W): one-hot per class or class colours.

    Args:
        encoding: ``"onehot"`` (channel c is 1 where the class is c) or ``"color"``.
        in_key: the class-id map.
        out_key: the image written.
    """

    def __init__(self, encoding: str = "onehot", in_key: str = "semantic", out_key: str = "semantic_image") -> None:
        if encoding not in ENCODINGS:
            raise ValueError(f"encoding must be one of {ENCODINGS}, got {encoding!r}")
        super().__init__(in_keys=[in_key], out_keys=[out_key])
        self.encoding = encoding

    def _apply_transform(self, semantic: torch.Tensor) -> torch.Tensor:
        ids = semantic.long()
        if self.encoding == "onehot":
            image = torch.nn.functional.one_hot(ids, len(SEMANTIC_CLASSES)).to(torch.float32)
        else:
            image = CLASS_COLORS[ids]
        return image.movedim(-1, -3)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        in_spec = observation_spec[self.in_keys[0]]
        *batch, h, w = in_spec.shape
        observation_spec[self.out_keys[0]] = Bounded(
            0.0, 1.0, shape=(*batch, len(SEMANTIC_CLASSES), h, w), dtype=torch.float32, device=in_spec.device
        )
        return observation_spec
