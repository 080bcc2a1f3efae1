"""Camera RGB to the ``semantic`` observation through a trained SegNet, inside the env pipeline."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase
from torchrl.data import Bounded, Composite
from torchrl.envs.transforms import Transform

from abn_torchrl.scene.renderer import SEMANTIC_CLASSES


class SegNetSegmentation(Transform):
    """``rgb`` uint8 (..., H, W, 3) -> ``semantic`` uint8 (..., H, W): the SegNet's argmax class.

    The output has the simulator's ``semantic`` dtype, shape and spec (0 floor, 1 wall, 2 furniture),
    so :class:`~abn_torchrl.transforms.SegmentationToImage` and a DQN trained on the simulator's
    ground truth read it unchanged. The network is frozen and runs in eval mode.

    Args:
        segnet: a :class:`~abn_torchrl.modules.SegNet` (any module mapping (N, 3, H, W) in [0, 1]
            to class scores with a ``predict`` method).
        in_key: the camera image.
        out_key: the class-id map written.
    """

    def __init__(self, segnet: torch.nn.Module, in_key: str = "rgb", out_key: str = "semantic") -> None:
        super().__init__(in_keys=[in_key], out_keys=[out_key])
        self.segnet = segnet.eval().requires_grad_(False)

    def _apply_transform(self, rgb: torch.Tensor) -> torch.Tensor:
        self.segnet.eval()
        return self.segnet.predict(rgb)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        in_key = self.in_keys[0]
        if in_key not in observation_spec.keys(True):
            raise KeyError(f"SegNetSegmentation needs {in_key!r} in the observations")
        in_spec = observation_spec[in_key]
        observation_spec[self.out_keys[0]] = Bounded(
            0, len(SEMANTIC_CLASSES) - 1, shape=in_spec.shape[:-1], dtype=torch.uint8, device=in_spec.device
        )
        return observation_spec
