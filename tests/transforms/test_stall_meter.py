"""StallMeter: the steps spent in one place in the sub-goal vector; turning in place raises it step by step,
driving away resets it, and a reset or a re-transformed observation behaves."""

from __future__ import annotations

import pytest
import torch
from torchrl.envs import check_env_specs

from abn_torchrl.config import ConfigError
from abn_torchrl.envs import make_env
from abn_torchrl.transforms import StallMeter

WINDOW = 4
CFG = {"input": "semantic", "layout": ["empty_room"], "image_size": 16, "planner_iterations": 300,
       "previous_action": 2, "stall_meter": WINDOW}  # fmt: skip
FORWARD, LEFT = 0, 1


def test_turning_in_place_fills_the_meter_step_by_step_up_to_one_and_it_follows_the_past_actions(scripted):
    env = make_env(CFG, seed=0)
    check_env_specs(env, seed=0)
    assert env.reset()["subgoal_features"][8] == 0  # angle, distance, 2 x 3 one-hots, then the meter
    rollout = env.rollout(6, policy=scripted([LEFT] * 6), break_when_any_done=False)
    torch.testing.assert_close(rollout["next", "stall"][:, 0], torch.tensor([0.25, 0.5, 0.75, 1.0, 1.0, 1.0]))
    torch.testing.assert_close(rollout["next", "subgoal_features"][:, 8], rollout["next", "stall"][:, 0])
    assert rollout["next", "subgoal_features"].shape[-1] == 9


def test_driving_away_empties_the_meter_and_a_reset_starts_it_at_zero(scripted):
    env = make_env(CFG, seed=0)
    td = env.reset()
    start = td["pose"][:2].clone()
    # the empty room has space ahead of most starts; the meter is checked against the distance driven
    rollout = env.rollout(6, policy=scripted([LEFT, LEFT, FORWARD, FORWARD, FORWARD, LEFT]), auto_reset=False,
                          tensordict=td, break_when_any_done=True)  # fmt: skip
    poses = rollout["next", "pose"][:, :2]
    meter = rollout["next", "stall"][:, 0].tolist()
    assert meter[:2] == [0.25, 0.5]
    left_at = next(i for i, p in enumerate(poses) if torch.linalg.vector_norm(p - start) > 0.5)
    assert meter[left_at] == 0.0  # the third forward step of 0.25 m is 0.75 m from the start
    assert all(m <= 0.5 for m in meter[left_at:])
    assert env.reset()["stall"].item() == 0.0


def test_a_re_transformed_observation_keeps_its_meter(scripted):
    env = make_env(CFG, seed=0)
    rollout = env.rollout(3, policy=scripted([LEFT] * 3), break_when_any_done=False)
    last = rollout["next"][-1]
    again = env.transform(last.exclude("subgoal_features", "image").clone())
    torch.testing.assert_close(again["subgoal_features"], last["subgoal_features"])


def test_bad_windows_are_errors_naming_the_key():
    with pytest.raises(ConfigError, match="env.stall_meter must be a number of steps"):
        make_env(CFG | {"stall_meter": -1}, seed=0)
    with pytest.raises(ConfigError, match="env.stall_meter"):
        make_env(CFG | {"stall_meter": True}, seed=0)
    with pytest.raises(ValueError, match="radius must be positive"):
        StallMeter(4, radius=0.0)
    assert make_env(CFG | {"stall_meter": 0}, seed=0).reset()["subgoal_features"].shape == (8,)
