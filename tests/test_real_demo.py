"""The real-proxy demo (paper Fig. 7): the GIF figure and the app's config checks."""

from __future__ import annotations

import imageio.v2 as imageio
import numpy as np
import pytest

from abn_torchrl.app import check_config
from abn_torchrl.checkpoint import save_checkpoint
from abn_torchrl.config import ConfigError, compose_app
from abn_torchrl.explain.figures import save_rollout_gif
from abn_torchrl.modules import SegNet
from abn_torchrl.real_demo import validate
from abn_torchrl.scene import load_layout


def test_the_gif_has_one_frame_per_step(tmp_path):
    steps, size = 3, 16
    rng = np.random.default_rng(0)
    onehot = np.eye(3)[rng.integers(3, size=(steps, size, size))].transpose(0, 3, 1, 2)
    poses = np.array([[1.0 + 0.25 * t, 1.0, 0.0] for t in range(steps + 1)])
    episode = {"start": (1.0, 1.0, 0.0), "goal": (2.0, 1.0), "path": poses[:, :2], "subgoals": poses[1:, :2]}
    camera = rng.integers(0, 256, (steps, size, size, 3), dtype=np.uint8)
    maps, actions = rng.random((steps, size, size)), np.array([0, 1, 2])
    homes = [load_layout("empty_room")] * (steps + 1)
    path = save_rollout_gif(tmp_path / "demo.gif", homes, poses, onehot, maps, actions, "semantic", episode,
                            camera=camera)  # fmt: skip
    frames = imageio.mimread(path)
    assert len(frames) == steps and frames[0].shape[1] > 3 * frames[0].shape[0]  # four panels side by side
    without_camera = imageio.mimread(save_rollout_gif(tmp_path / "sim.gif", homes, poses, onehot, maps, actions,
                                                      "semantic", episode))  # fmt: skip
    assert len(without_camera) == steps and without_camera[0].shape[1] < frames[0].shape[1]


def compose_demo(*overrides: str):
    return compose_app("real_demo", overrides)


def test_the_committed_agents_pass_the_checks():
    check_config(compose_demo(), validate)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("dqn_checkpoint=checkpoints/dqn_rgb.pt", "needs a semantic agent"),
        ("real_proxy.segnet=checkpoints/dqn_semantic.pt", "real_proxy.segnet"),
        ("layouts=[attic]", "layouts"),
        ("max_steps=0", "max_steps"),
        ("real_proxy.env.appearance=sim", "real_proxy.env.appearance must be a held-out appearance"),
        ("seed=0", r"seed: episode seeds \[0, 3\) overlap the seeds of the training run of checkpoints/dqn_semantic"),
        ("seed=4099999", r"seed: .* overlap the seeds of the views of real_proxy\.segnet \(segnet\.val_seed\)"),
    ],
)
def test_bad_values_are_refused_naming_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        check_config(compose_demo(override), validate)


def test_a_segnet_for_another_image_size_is_refused(tmp_path):
    net = SegNet(n_classes=3, channels=(4, 8), convs_per_stage=1)
    state = {"kind": "segnet", "state": net.state_dict(), "n_classes": 3, "channels": [4, 8], "convs_per_stage": 1}
    segnet = save_checkpoint(tmp_path / "segnet.pt", state | {"image_size": 32})
    with pytest.raises(ConfigError, match="real_proxy.segnet was trained on 32 px images; .* reads 64 px"):
        check_config(compose_demo(f"real_proxy.segnet={segnet}"), validate)
