"""StallTermination: a training episode that stays in one place ends there, with the penalty, and one that
drives on does not; the evaluation env never has it."""

from __future__ import annotations

import torch
from torchrl.envs import check_env_specs

from abn_torchrl.envs import make_env
from abn_torchrl.train_dqn import make_training_env
from abn_torchrl.transforms import ended_by_stall

LIMIT, PENALTY = 4, -15.0
CFG = {"input": "semantic", "layout": ["empty_room"], "image_size": 16, "planner_iterations": 300,
       "rewards": {"step": -0.05}}  # fmt: skip
FORWARD, LEFT = 0, 1


def test_turning_in_place_ends_the_episode_at_the_limit_with_the_penalty_and_a_reset_starts_again(scripted):
    env = make_training_env(CFG, 1, LIMIT, PENALTY, seed=0)
    check_env_specs(env, seed=0)
    rollout = env.rollout(10, policy=scripted([LEFT] * 10), break_when_any_done=True)
    assert rollout.shape == (LIMIT,)
    assert rollout["next", "terminated"][:, 0].tolist() == [False] * (LIMIT - 1) + [True]
    assert not rollout["next", "truncated"].any() and not rollout["next", "collision"].any()
    assert ended_by_stall(rollout["next"])[:, 0].tolist() == [False] * (LIMIT - 1) + [True]
    torch.testing.assert_close(rollout["next", "reward"][:, 0], torch.tensor([-0.05] * (LIMIT - 1) + [PENALTY - 0.05]))
    torch.testing.assert_close(rollout["next", "episode_reward"][-1], torch.tensor([PENALTY - 0.05 * LIMIT]))
    again = env.reset()
    assert again["stay"].item() == 0.0
    assert not env.rollout(LIMIT - 1, policy=scripted([LEFT] * (LIMIT - 1)), auto_reset=False, tensordict=again,
                           break_when_any_done=True)["next", "done"].any()  # fmt: skip


def test_a_robot_that_drives_on_is_not_stopped(scripted):
    env = make_training_env(CFG, 1, LIMIT, PENALTY, seed=0)
    # the second forward step (0.25 m each, straight) leaves the 0.5 m stay one step before the limit, and
    # the new stay starts there
    actions = [LEFT, LEFT, FORWARD, FORWARD, LEFT, LEFT, LEFT]
    rollout = env.rollout(len(actions), policy=scripted(actions), break_when_any_done=True)
    assert rollout["next", "stay"][:, 0].tolist() == [0.25, 0.5, 0.75, 0.0, 0.25, 0.5, 0.75]
    assert not rollout["next", "done"].any()
    assert (rollout["next", "reward"] > PENALTY / 2).all()


def test_the_evaluation_env_keeps_the_papers_episodes(scripted):
    rollout = make_env(CFG, seed=0).rollout(2 * LIMIT, policy=scripted([LEFT] * 2 * LIMIT), break_when_any_done=True)
    assert rollout.shape == (2 * LIMIT,) and not rollout["next", "done"].any()
    off = make_training_env(CFG, 1, 0, PENALTY, seed=0)  # stall_limit 0: off
    assert off.rollout(2 * LIMIT, policy=scripted([LEFT] * 2 * LIMIT), break_when_any_done=True).shape == (2 * LIMIT,)
