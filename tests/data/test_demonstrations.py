"""The teachers' demonstrations: collector batches of real SAPIEN episodes that reach the goal, the same for a seed."""

from __future__ import annotations

from functools import partial

import pytest
import torch
from omegaconf import OmegaConf

from abn_torchrl.data import TEACHERS, demonstrations
from abn_torchrl.train_dqn import make_training_env

TINY_ENV = ["env.layout=[living_room]", "env.image_size=16", "env.max_steps=80", "env.planner_min_iterations=200"]


def drive(compose_config, teacher: str, seed: int, frames: int = 128) -> list:
    env_cfg = OmegaConf.to_container(compose_config("train_dqn", TINY_ENV).env, resolve=True)
    env_fn = partial(make_training_env, env_cfg, seed=seed)
    return list(demonstrations(env_fn, teacher, frames=frames, frames_per_batch=64))


@pytest.mark.parametrize("teacher", TEACHERS)
def test_a_teacher_drives_the_clutter_episodes_to_their_goals_as_collector_batches(compose_config, teacher):
    batches = drive(compose_config, teacher, seed=6000000)
    assert [b.batch_size for b in batches] == [torch.Size([64])] * 2
    steps = torch.cat(batches)
    done = steps["next", "done"].squeeze(-1)
    assert done.sum() >= 2 and steps["next", "success"][done].all()  # every finished episode at its goal
    assert not steps["next", "collision"].any() and steps["action"].unique().numel() == 3
    traj = steps["collector", "traj_ids"]
    assert (traj.diff() == done[:-1].long()).all()  # a new trajectory id exactly after each episode's end
    assert steps["image"].flatten(1).std(dim=1).min() > 0  # the camera's views, not a placeholder image
    again, other = (torch.cat(drive(compose_config, teacher, seed, frames=64)) for seed in (6000000, 6000001))
    assert torch.equal(again["action"], steps["action"][:64]) and not torch.equal(other["pose"], steps["pose"][:64])


def test_an_unknown_teacher_is_refused_before_an_env_is_built():
    choices = r"\['replanner', 'geodesic', 'oracle'\]"
    with pytest.raises(ValueError, match=rf"unknown teacher 'expert'; choose one of {choices}"):
        next(demonstrations(lambda: pytest.fail("built an env"), "expert", frames=64, frames_per_batch=64))
