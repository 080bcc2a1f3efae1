"""The Gymnasium interface: registration, Gymnasium's own checker, torchrl's GymEnv, parity with HomeNavEnv."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from torchrl.envs import GymEnv, check_env_specs

from abn_torchrl.envs import HomeNavEnv, HomeNavGymEnv
from abn_torchrl.scene import available_layouts

ENV_ID = "abn_torchrl/HomeNav-v0"
SENSORS = ("rgb", "depth", "semantic")
SMALL = {"image_size": 16, "planner_min_iterations": 200}


def test_importing_the_package_registers_the_env_without_loading_the_simulator():
    code = (
        "import sys, abn_torchrl, gymnasium\n"
        f"assert {ENV_ID!r} in gymnasium.registry\n"
        "assert 'torchrl' not in sys.modules and 'sapien' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_gymnasium_check_env_passes_with_warnings_as_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make(ENV_ID, sensors=SENSORS, render_mode="rgb_array", **SMALL)
        env.reset(seed=0)  # through gymnasium's passive checker and order enforcer too
        env.step(env.action_space.sample())
        env.render()
        assert isinstance(env.unwrapped, HomeNavGymEnv)
        check_env(env.unwrapped)  # also makes the env without a render mode, and closes it twice


def test_torchrl_gym_env_has_homenav_specs_and_episodes():
    gym_env = GymEnv(ENV_ID, categorical_action_encoding=True, sensors=SENSORS, **SMALL)
    check_env_specs(gym_env, seed=0)
    env = HomeNavEnv(sensors=SENSORS, **SMALL)
    ours, theirs = env.observation_spec, gym_env.observation_spec
    keys = set(ours.keys())
    assert set(theirs.keys()) == keys
    for key in keys:  # one table: the same shapes, dtypes and bounds (torchrl reads flags as unbounded bools)
        assert (theirs[key].shape, theirs[key].dtype) == (ours[key].shape, ours[key].dtype), key
        if key not in ("collision", "success"):
            assert torch.equal(theirs[key].space.low, ours[key].space.low), key
            assert torch.equal(theirs[key].space.high, ours[key].space.high), key
    assert gym_env.action_spec == env.action_spec  # Categorical(3), int64
    assert set(gym_env.full_done_spec.keys()) == set(env.full_done_spec.keys())
    assert (gym_env.reward_spec.shape, gym_env.reward_spec.dtype) == (env.reward_spec.shape, env.reward_spec.dtype)
    env.set_seed(3)
    expected, got = env.reset(), gym_env.reset(seed=3)
    keys = set(expected.keys())
    assert set(got.keys()) == keys
    for key in keys:
        assert torch.equal(got[key], expected[key]), key


def test_same_seed_gives_the_same_episodes_in_both_interfaces():
    options = {"layout": [name for name in available_layouts() if name != "empty_room"], "sensors": SENSORS}
    options |= {"appearance": "real", **SMALL}  # real: camera and depth noise drawn from the seeded stream too
    env, gym_env = HomeNavEnv(**options), gym.make(ENV_ID, **options)
    actions = np.random.default_rng(0).choice(3, size=12, p=[0.6, 0.2, 0.2])
    for seed in (3, 4):
        env.set_seed(seed)
        episodes = [(env.reset(), gym_env.reset(seed=seed)[0])]
        episodes.append((env.reset(), gym_env.reset()[0]))  # the stream goes on alike
        for td, obs in episodes:
            assert set(obs) == set(td.keys()) - {"done", "terminated", "truncated"}
            for key, value in obs.items():
                np.testing.assert_array_equal(value, td[key].numpy(), err_msg=key)
        for action in actions:
            td["action"] = torch.tensor(int(action))
            td = env.step(td)["next"]
            obs, reward, terminated, truncated, _ = gym_env.step(action)
            for key, value in obs.items():
                np.testing.assert_array_equal(value, td[key].numpy(), err_msg=key)
            assert (reward, terminated, truncated) == tuple(td[k].item() for k in ("reward", "terminated", "truncated"))
            if terminated or truncated:
                break
    assert env.episode.start == gym_env.unwrapped.core.episode.start


def test_rgb_array_render_is_a_top_down_map_that_follows_the_robot():
    env = gym.make(f"abn_torchrl:{ENV_ID}", render_mode="rgb_array", **SMALL)  # gymnasium's "module:id" form
    assert env.metadata["render_fps"] > 0
    env.reset(seed=1)
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 10  # a drawing, not a blank frame
    for _ in range(4):
        env.step(1)  # turning in place: the heading arrow moves
    later = env.render()
    assert later.shape == first.shape and not np.array_equal(later, first)


def test_invalid_actions_and_options_are_rejected():
    env = HomeNavGymEnv("empty_room", **SMALL)
    env.reset(seed=0)
    for action in (3, -1, 1.0, np.array([0, 1])):
        with pytest.raises(ValueError, match="action"):
            env.step(action)
    with pytest.raises(TypeError, match="unknown options"):
        gym.make(ENV_ID, laser=True)
    with pytest.raises(ValueError, match="render_mode"):
        HomeNavGymEnv(render_mode="human")
