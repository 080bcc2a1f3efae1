"""TeacherLabel: the geodesic teacher's action in every state, whoever drives; specs, resets and its first use in
the env it was appended to."""

from __future__ import annotations

import numpy as np
import torch
from torchrl.envs import check_env_specs

from abn_torchrl.envs import GeodesicTeacher, make_env
from abn_torchrl.transforms import TeacherLabel

CFG = {"input": "semantic", "layout": ["living_room"], "image_size": 16, "planner_min_iterations": 200,
       "clutter": {"min_count": 1, "max_count": 2, "blocking": 1}}  # fmt: skip


def test_every_state_a_random_driver_visits_gets_the_teachers_action_for_it():
    env = make_env(CFG, seed=0)
    env.append_transform(TeacherLabel(GeodesicTeacher))
    check_env_specs(env, seed=0)
    shadow = GeodesicTeacher(env)  # a second teacher, asked about the same states
    rng = np.random.default_rng(0)
    env.set_seed(1)
    state, labels, episodes = env.reset(), [], 0
    for _ in range(60):
        label = state["teacher_action"].item()
        assert label == shadow.act()
        labels.append(label)
        state = env.step(state.set("action", torch.tensor(int(rng.integers(3)))))["next"]
        if state["done"].item():
            state, episodes = env.reset(), episodes + 1
    assert episodes >= 1 and len(set(labels)) == 3  # across resets, and every action somewhere
