"""HomeNavEnv: specs, seeding, rewards and termination, collisions, follower and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
import yaml
from tensordict import TensorDict
from torchrl.envs import check_env_specs

from abn_torchrl.envs import HomeNavEnv, follow_episode
from abn_torchrl.envs.episodes import EpisodeError
from abn_torchrl.scene import LayoutError, available_layouts

HOMES = [name for name in available_layouts() if name != "empty_room"]
SMALL = {"image_size": 16, "planner_min_iterations": 200}


def fixed_room(tmp_path, start, goal, furniture=()) -> str:
    """An empty 5 m x 5 m room with a fixed start (x, y, yaw_deg) and goal, as a layout file."""
    path = tmp_path / "fixed.yaml"
    data = {"name": "fixed", "size": [5.0, 5.0], "start": list(start), "goal": list(goal), "furniture": list(furniture)}
    path.write_text(yaml.safe_dump(data))
    return str(path)


def act(env: HomeNavEnv, td: TensorDict, action: int) -> TensorDict:
    td["action"] = torch.tensor(action)
    return env.step(td)["next"]


@pytest.mark.parametrize("sensors", [("rgb",), ("depth",), ("semantic",), ("rgb", "depth", "semantic")])
def test_specs_hold_and_only_requested_sensors_are_rendered(sensors):
    env = HomeNavEnv("living_room", sensors=sensors, seed=0, **SMALL)
    check_env_specs(env, seed=0)
    td = env.reset()
    assert {key for key in ("rgb", "depth", "semantic") if key in td} == set(sensors)
    shapes = {"rgb": (16, 16, 3), "depth": (1, 16, 16), "semantic": (16, 16)}
    for key in sensors:
        assert td[key].shape == shapes[key]
    assert td["subgoal"].shape == (2,) and td["pose"].shape == (3,)
    assert td["collision"].dtype == torch.bool and td["goal_distance"].shape == (1,)
    rollout = env.rollout(20, break_when_any_done=False)["next"]  # every value inside the declared bounds
    assert env.observation_spec.is_in(rollout.select(*env.observation_spec.keys()))


def test_same_seed_gives_same_episode_and_observations(scripted):
    actions = torch.from_numpy(np.random.default_rng(0).integers(0, 3, size=15))
    runs = []
    for _ in range(2):
        env = HomeNavEnv(HOMES, sensors=("semantic", "depth"), seed=7, **SMALL)
        runs.append((env, env.rollout(15, policy=scripted(actions), break_when_any_done=False)))
    (env_a, first), (env_b, second) = runs
    assert (env_a.episode.start, env_a.episode.goal) == (env_b.episode.start, env_b.episode.goal)
    assert env_a.episode.path.tobytes() == env_b.episode.path.tobytes()
    for key in ("semantic", "subgoal", "pose"):
        assert torch.equal(first[key], second[key])
    assert torch.equal(first["next", "depth"], second["next", "depth"])
    assert torch.equal(first["next", "reward"], second["next", "reward"])


def test_set_seed_reproduces_start_goal_and_path():
    env = HomeNavEnv(HOMES, seed=0, **SMALL)
    episodes = []
    for seed in (3, 4, 3):
        env.set_seed(seed)
        td = env.reset()
        episodes.append((env.episode.world.layout.name, env.episode.start, env.episode.goal, env.episode.path, td))
    (name_a, start_a, goal_a, path_a, td_a), (_, start_b, _, _, _), (name_c, start_c, goal_c, path_c, td_c) = episodes
    assert (name_a, start_a, goal_a) == (name_c, start_c, goal_c)
    assert path_a.tobytes() == path_c.tobytes()
    assert torch.equal(td_a["semantic"], td_c["semantic"])
    assert start_a != start_b


def episodes_turning_in_place(env: HomeNavEnv, count: int) -> list[tuple[tuple, bool]]:
    """(layout, start, goal) of ``count`` episodes that each time out turning, and whether each was a replay."""
    drawn = []
    for _ in range(count):
        td = env.reset()
        drawn.append(((env.episode.world.layout.name, env.episode.start, env.episode.goal), env.core.replaying))
        while not td["done"].item():
            td = act(env, td, 1)
    return drawn


def test_replay_failed_redraws_failed_episodes_and_leaves_the_stream_of_new_ones_alone():
    plain = episodes_turning_in_place(HomeNavEnv(HOMES, seed=5, max_steps=2, **SMALL), 8)
    replayed = episodes_turning_in_place(HomeNavEnv(HOMES, seed=5, max_steps=2, replay_failed=0.5, **SMALL), 8)
    assert not any(again for _, again in plain)
    fresh = [episode for episode, again in replayed if not again]
    assert fresh == [episode for episode, _ in plain[: len(fresh)]]
    replays = [i for i, (_, again) in enumerate(replayed) if again]
    assert replays and all(replayed[i][0] in [episode for episode, _ in replayed[:i]] for i in replays)


def test_replay_failed_never_replays_a_success():
    env = HomeNavEnv(HOMES, seed=2, replay_failed=0.9, **SMALL)
    assert follow_episode(env, 3)["next", "success"][-1].item()
    env.reset()  # a failure would be replayed with probability 0.9 here
    assert not env.core.replaying


def test_start_and_goal_are_free_and_far_enough_apart():
    env = HomeNavEnv(HOMES, seed=1, **SMALL)
    for _ in range(10):
        env.reset()
        start, goal = env.episode.start, env.episode.goal
        assert env.is_free(*start[:2]) and env.is_free(*goal)
        assert math.dist(start[:2], goal) >= env.config.min_goal_distance
        assert np.linalg.norm(np.diff(env.episode.subgoals, axis=0), axis=1).max() <= env.config.subgoal_spacing + 1e-9
        np.testing.assert_allclose(env.episode.subgoals[-1], goal)


def test_forward_into_a_wall_is_a_crash_and_the_robot_stays(tmp_path):
    env = HomeNavEnv(fixed_room(tmp_path, start=(4.55, 2.5, 0.0), goal=(1.0, 2.5)), seed=0, **SMALL)
    td = env.reset()
    before = env.pose
    out = act(env, td, 0)  # the wall is 0.45 m ahead: the 0.25 m step would bring it within 0.22 m
    assert out["collision"].item() and out["terminated"].item() and out["done"].item()
    assert not out["truncated"].item()
    assert out["reward"].item() == pytest.approx(-5.0)
    assert env.pose == before and env.is_free(*env.pose[:2])


def test_sub_goal_reward_progress_reward_and_success(tmp_path):
    env = HomeNavEnv(fixed_room(tmp_path, start=(1.0, 2.5, 0.0), goal=(3.6, 2.5)), seed=0, **SMALL)
    td = env.reset()
    subgoals = env.episode.subgoals
    assert len(subgoals) == 3  # 2.6 m split into pieces of at most 1 m
    rewards, reached = [], []
    while not td["done"].item():
        before = env.core.subgoal_index
        td = act(env, td, 0)
        rewards.append(td["reward"].item())
        reached.append(env.core.subgoal_index > before or td["success"].item())
    assert td["success"].item() and td["terminated"].item() and not td["collision"].item()
    assert td["goal_distance"].item() < 0.5
    plain = [r for r, hit in zip(rewards, reached, strict=False) if not hit]
    hits = [r for r, hit in zip(rewards, reached, strict=False) if hit]
    assert plain == pytest.approx([4.0 * 0.25] * len(plain))  # straight at the sub-goal: r_dist = 4 * 0.25
    assert len(hits) == 3  # two intermediate sub-goals and the goal
    assert all(30.0 - 1.0 <= r <= 30.0 + 1.0 for r in hits)  # r_goal plus that step's progress term


def test_the_looked_ahead_sub_goals_follow_the_current_one_and_repeat_the_goal_past_the_end(tmp_path):
    room = fixed_room(tmp_path, start=(1.0, 2.5, 90.0), goal=(3.6, 2.5))
    env = HomeNavEnv(room, seed=0, subgoal_lookahead=2, **SMALL)
    check_env_specs(env)
    td = env.reset()
    subgoals = env.episode.subgoals  # three, along y = 2.5, the robot facing +y (they lie to its right)
    while not td["done"].item():
        index, (x, y, yaw) = env.core.subgoal_index, env.pose
        ahead = [subgoals[min(index + k, len(subgoals) - 1)] for k in (1, 2)]
        expected = [v for sx, sy in ahead for v in (math.atan2(sy - y, sx - x) - yaw, math.hypot(sx - x, sy - y))]
        torch.testing.assert_close(td["subgoal_ahead"], torch.tensor(expected, dtype=torch.float32))
        td = act(env, td, 0 if env.pose[2] < 0.1 else 2)  # turn right to face the goal, then drive
    assert td["success"].item()
    with pytest.raises(ValueError, match="subgoal_lookahead must be a number of sub-goals"):
        HomeNavEnv(subgoal_lookahead=-1)


def test_turns_change_heading_by_turn_angle_and_give_no_reward(tmp_path):
    env = HomeNavEnv(fixed_room(tmp_path, start=(2.5, 2.5, 170.0), goal=(0.5, 0.5)), seed=0, **SMALL)
    td = env.reset()
    td = act(env, td, 1)
    assert env.pose[2] == pytest.approx(math.radians(170 + 22.5 - 360))
    assert td["reward"].item() == 0.0
    td = act(env, td, 2)
    assert env.pose[2] == pytest.approx(math.radians(170))
    angle, distance = td["subgoal"].tolist()
    sx, sy = env.episode.subgoals[0]
    assert distance == pytest.approx(math.hypot(sx - 2.5, sy - 2.5), abs=1e-5)
    assert -math.pi < angle <= math.pi


def test_the_proximity_term_charges_every_step_that_ends_within_its_gap_of_an_obstacle(tmp_path):
    # 0.23 m between the robot (radius 0.22 m) and the wall at x = 5, facing the goal's side of the room
    layout = fixed_room(tmp_path, start=(4.55, 2.5, 180.0), goal=(1.0, 2.5))
    env = HomeNavEnv(layout, seed=0, rewards={"proximity": -2.0, "proximity_m": 0.3}, **SMALL)
    td = act(env, env.reset(), 1)  # a turn in place gives nothing but the proximity term
    assert td["reward"].item() == pytest.approx(-2.0 * (1 - 0.23 / 0.3), abs=1e-5)
    td = act(env, act(env, td, 2), 0)  # 0.25 m on, away from the wall: 0.48 m of gap, no charge
    assert td["reward"].item() == pytest.approx(4.0 * 0.25, abs=1e-5)
    plain = HomeNavEnv(layout, seed=0, **SMALL)
    assert act(plain, plain.reset(), 1)["reward"].item() == 0.0  # off by default
    with pytest.raises(ValueError, match="rewards.proximity_m must be > 0"):
        HomeNavEnv(layout, rewards={"proximity": -1.0, "proximity_m": 0.0}, **SMALL)


def test_a_collision_margin_crashes_a_step_that_ends_within_it_of_an_obstacle(tmp_path):
    # facing the wall at x = 5 from 0.8 m: two forward steps end 0.55 m and 0.30 m from it (0.08 m of gap)
    layout = fixed_room(tmp_path, start=(4.2, 2.5, 0.0), goal=(1.0, 2.5))
    plain, margin = (HomeNavEnv(layout, seed=0, collision_margin=m, **SMALL) for m in (0.0, 0.15))
    for env, crashed in ((plain, False), (margin, True)):
        td = act(env, act(env, env.reset(), 0), 0)
        assert td["collision"].item() is crashed and td["done"].item() is crashed
    assert plain.pose[0] == pytest.approx(4.7) and margin.pose[0] == pytest.approx(4.45)  # the crash did not move it
    with pytest.raises(ValueError, match=r"collision_margin must be at most planning_margin \(0\.18\)"):
        HomeNavEnv(layout, collision_margin=0.2, **SMALL)
    with pytest.raises(ValueError, match="collision_margin must be non-negative"):
        HomeNavEnv(layout, collision_margin=-0.1, **SMALL)


def test_episode_truncates_after_max_steps(tmp_path):
    env = HomeNavEnv(fixed_room(tmp_path, start=(2.5, 2.5, 0.0), goal=(0.6, 0.6)), max_steps=5, seed=0, **SMALL)
    td = env.reset()
    for step in range(5):
        td = act(env, td, 1)
        assert td["done"].item() == (step == 4)
    assert td["truncated"].item() and not td["terminated"].item()


@pytest.mark.parametrize("layout", HOMES)
def test_scripted_follower_reaches_the_goal(layout):
    env = HomeNavEnv(layout, image_size=16, seed=0)
    for seed in range(4):
        rollout = follow_episode(env, seed)
        assert rollout["next", "success"][-1].item(), f"{layout} seed {seed}: follower did not reach the goal"
        assert not rollout["next", "collision"].any()


def test_random_actions_never_leave_the_robot_inside_an_obstacle():
    env = HomeNavEnv(HOMES, seed=5, image_size=16, max_steps=60)
    rng = np.random.default_rng(0)
    td, crashes = env.reset(), 0
    for action in rng.choice(3, size=1500, p=[0.6, 0.2, 0.2]):
        td = act(env, td, int(action))
        assert env.is_free(*env.pose[:2])
        crashes += int(td["collision"].item())
        if td["done"].item():
            td = env.reset()
    assert crashes > 0  # the fuzzing did hit things


def test_a_thin_pole_beside_the_step_is_a_crash_though_both_ends_are_free(tmp_path):
    # the lamp's base disc (radius 0.03 m) stands 0.245 m beside the middle of a 0.25 m step:
    # start and end keep the 0.22 m footprint clear, the swept disc in between does not
    lamp = {"kind": "lamp", "position": [2.125, 2.745], "size": [0.1, 0.1, 1.6]}
    env = HomeNavEnv(fixed_room(tmp_path, start=(2.0, 2.5, 0.0), goal=(4.5, 4.5), furniture=[lamp]),
                     planning_margin=0.0, **SMALL)  # fmt: skip
    td = env.reset()
    assert env.is_free(2.0, 2.5) and env.is_free(2.25, 2.5)
    out = act(env, td, 0)
    assert out["collision"].item() and env.pose[:2] == (2.0, 2.5)


def test_is_free_matches_the_layout():
    env = HomeNavEnv("living_room", **SMALL)
    assert env.is_free(3.5, 3.2)  # open middle of the room
    assert not env.is_free(3.5, 0.55)  # on the sofa
    assert not env.is_free(0.1, 3.0)  # overlapping the west wall


@pytest.mark.parametrize("action", [torch.tensor(3), torch.tensor(-1), torch.tensor([0, 1]), torch.tensor(0.0)])
def test_invalid_actions_are_rejected(action):
    env = HomeNavEnv("empty_room", **SMALL)
    td = env.reset()
    td["action"] = action
    with pytest.raises(ValueError, match="action"):
        env.step(td)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"layout": "castle"}, LayoutError, "unknown layout 'castle'"),
        ({"sensors": ("lidar",)}, ValueError, "sensors"),
        ({"image_size": 0}, ValueError, "image_size"),
        ({"image_size": -8}, ValueError, "image_size"),
        ({"appearance": "cartoon"}, ValueError, "appearance"),
        ({"forward_step": 0}, ValueError, "forward_step"),
        ({"replay_failed": 1.0}, ValueError, "replay_failed must be a probability"),
        ({"laser": True}, TypeError, "unknown options"),
    ],
)
def test_bad_options_fail_with_clear_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        HomeNavEnv(**kwargs)


def test_start_inside_furniture_is_rejected(tmp_path):
    table = {"kind": "table", "position": [2.5, 2.5], "size": [1.0, 1.0, 0.7]}
    with pytest.raises(LayoutError, match="start .* inside furniture"):
        HomeNavEnv(fixed_room(tmp_path, start=(2.5, 2.5, 0.0), goal=(0.5, 0.5), furniture=[table]))


def test_start_too_close_for_the_robot_is_rejected(tmp_path):
    with pytest.raises(ValueError, match="start .* robot needs"):
        HomeNavEnv(fixed_room(tmp_path, start=(0.15, 2.5, 0.0), goal=(4.0, 2.5)))


def test_a_home_that_yields_no_episode_is_passed_over_in_a_pool_and_an_error_alone(tmp_path):
    """Start and goal on either side of a wall without a door: never plannable."""
    sealed = tmp_path / "sealed.yaml"
    sealed.write_text(yaml.safe_dump({
        "name": "sealed", "size": [5.0, 3.0], "start": [1.0, 1.5, 0.0], "goal": [4.0, 1.5],
        "walls": [{"start": [2.5, 0.0], "end": [2.5, 3.0], "thickness": 0.1}],
    }))  # fmt: skip
    small = {"sensors": (), "image_size": 16, "planner_iterations": 200, "planner_min_iterations": 50}
    pool = HomeNavEnv([str(sealed), "empty_room"], seed=0, **small)
    layouts = set()
    for seed in range(6):
        pool.set_seed(seed)
        pool.reset()
        layouts.add(pool.episode.world.layout.name)
    assert layouts == {"empty_room"}
    with pytest.raises(EpisodeError, match="sealed"):
        HomeNavEnv(str(sealed), seed=0, **small).reset()
