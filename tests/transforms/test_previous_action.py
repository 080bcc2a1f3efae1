"""PreviousAction: the last action's one-hot in the sub-goal vector, zeros after a reset."""

from __future__ import annotations

import pytest
import torch
from torchrl.envs import check_env_specs

from abn_torchrl.config import ConfigError
from abn_torchrl.envs import make_env

CFG = {"input": "semantic", "layout": ["empty_room"], "image_size": 16, "planner_iterations": 300,
       "previous_action": True}  # fmt: skip


def test_the_sub_goal_vector_ends_with_the_previous_action(scripted):
    env = make_env(CFG, seed=0)
    check_env_specs(env, seed=0)
    td = env.reset()
    assert td["subgoal_features"].shape == (5,) and not td["subgoal_features"][2:].any()
    actions = torch.tensor([2, 0, 1, 1])
    rollout = env.rollout(4, policy=scripted(actions), break_when_any_done=False)
    one_hot = torch.nn.functional.one_hot(actions, 3).float()
    torch.testing.assert_close(rollout["next", "subgoal_features"][:, 2:], one_hot)
    torch.testing.assert_close(rollout["subgoal_features"][1:, 2:], one_hot[:-1])  # carried into the next step
    torch.testing.assert_close(rollout["next", "subgoal_features"][:, :2],
                               torch.stack([rollout["next", "subgoal"][:, 0] / torch.pi,
                                            rollout["next", "subgoal"][:, 1].clamp(0, 2) / 2], -1))  # fmt: skip


def test_a_re_transformed_observation_keeps_its_previous_action():
    env = make_env(CFG, seed=0)
    td = env.reset()
    td["action"] = torch.tensor(1)
    next_td = env.step(td)["next"]
    again = env.transform(next_td.exclude("subgoal_features", "image").clone())
    torch.testing.assert_close(again["subgoal_features"], next_td["subgoal_features"])


def test_a_history_of_three_actions_shifts_newest_first(scripted):
    env = make_env(CFG | {"previous_action": 3}, seed=0)
    check_env_specs(env, seed=0)
    actions = torch.tensor([2, 0, 1, 1])
    rollout = env.rollout(4, policy=scripted(actions), break_when_any_done=False)
    one_hot = torch.nn.functional.one_hot(actions, 3).float()
    history = rollout["next", "subgoal_features"][:, 2:].reshape(4, 3, 3)
    torch.testing.assert_close(history[:, 0], one_hot)
    torch.testing.assert_close(history[1:, 1], one_hot[:-1])
    torch.testing.assert_close(history[2:, 2], one_hot[:-2])
    assert not history[0, 1:].any() and not history[1, 2].any()  # nothing before the reset


def test_a_negative_history_is_a_config_error():
    with pytest.raises(ConfigError, match="env.previous_action"):
        make_env(CFG | {"previous_action": -1}, seed=0)


def test_without_the_option_the_vector_is_the_sub_goal_alone():
    assert make_env(CFG | {"previous_action": False}, seed=0).reset()["subgoal_features"].shape == (2,)
