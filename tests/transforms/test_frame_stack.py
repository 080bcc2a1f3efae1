"""FrameStack: the last K frames as the network image, the first one repeated after a reset."""

from __future__ import annotations

import pytest
import torch
from torchrl.envs import check_env_specs

from abn_torchrl.config import ConfigError
from abn_torchrl.envs import make_env
from abn_torchrl.envs.counterfactual import counterfactual_observation
from abn_torchrl.transforms import FrameStack

CFG = {"input": "semantic", "layout": ["empty_room"], "image_size": 16, "planner_iterations": 300, "frame_stack": 3}


def test_the_image_holds_the_last_frames_oldest_first():
    env = make_env(CFG, seed=0)
    check_env_specs(env, seed=0)
    rollout = env.rollout(5, policy=lambda td: td.set("action", torch.tensor(1)), break_when_any_done=False)
    frames = torch.cat([rollout["frame"][:1], rollout["next", "frame"]])  # the frames of steps 0..5
    assert rollout["image"].shape == (5, 9, 16, 16)
    assert not torch.equal(frames[1], frames[2])  # a left turn changes the view
    for t in range(6):
        expected = torch.cat([frames[max(t - 2, 0)], frames[max(t - 1, 0)], frames[t]])
        stacked = rollout["image"][t] if t < 5 else rollout["next", "image"][4]
        torch.testing.assert_close(stacked, expected)


def test_a_reset_fills_every_slot_with_the_first_frame():
    env = make_env(CFG, seed=0)
    env.rollout(3, break_when_any_done=False)
    td = env.reset()
    torch.testing.assert_close(td["image"], td["frame"].repeat(3, 1, 1))


def test_a_counterfactual_render_replaces_only_the_newest_frame():
    env = make_env(CFG | {"layout": ["living_room"], "image_size": 32}, seed=3)
    td = env.rollout(4, policy=lambda td: td.set("action", torch.tensor(1)), break_when_any_done=False)[-1]["next"]
    counterfactual = counterfactual_observation(env, td.clone())
    torch.testing.assert_close(counterfactual["image"][:-3], td["image"][:-3])
    torch.testing.assert_close(counterfactual["image"][-3:], counterfactual["frame"])


def test_one_frame_is_no_stack_and_bad_values_are_config_errors():
    assert make_env(CFG | {"frame_stack": 1}, seed=0).reset()["image"].shape == (3, 16, 16)
    for bad in (0, -2, True, "four"):
        with pytest.raises(ConfigError, match="env.frame_stack"):
            make_env(CFG | {"frame_stack": bad}, seed=0)
    with pytest.raises(ValueError, match="at least 2 frames"):
        FrameStack(1)
