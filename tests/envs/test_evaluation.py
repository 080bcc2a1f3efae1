"""Navigation trials and metrics: determinism for a seed, the metric arithmetic, and stalled time-outs."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import STALL_WINDOW_STEPS, run_trials, stalled, success_interval, summarize
from abn_torchrl.modules import NavQNetwork, make_q_actor

ENV = {"input": "semantic", "layout": ["living_room", "bedroom_corridor"], "image_size": 16, "max_steps": 30}


def test_trials_are_deterministic_for_a_seed():
    torch.manual_seed(0)
    actor = make_q_actor(NavQNetwork(3, channels=(8, 8, 8), hidden=16, image_size=16))
    env = make_env(ENV)
    with torch.no_grad():
        first = run_trials(env, actor, range(100, 104))
        second = run_trials(make_env(ENV), actor, range(100, 104))
    assert first == second
    assert summarize(first) == summarize(second)
    assert {t["layout"] for t in first} <= {"living_room", "bedroom_corridor"}


def test_summary_metrics_by_hand():
    trials = [
        {"success": True, "collision": False, "final_distance_m": 0.3, "steps": 20, "path_length_m": 4.0,
         "travelled_m": 5.0},
        {"success": False, "collision": True, "final_distance_m": 2.0, "steps": 7, "path_length_m": 3.0,
         "travelled_m": 1.0},
        {"success": True, "collision": False, "final_distance_m": 0.4, "steps": 9, "path_length_m": 2.0,
         "travelled_m": 1.9},
    ]  # fmt: skip
    metrics = summarize(trials)
    assert metrics["trials"] == 3 and metrics["successes"] == 2 and metrics["collisions"] == 1
    assert metrics["success_rate"] == pytest.approx(2 / 3)
    assert metrics["mean_final_distance_m"] == pytest.approx(0.9)
    assert metrics["spl"] == pytest.approx((4.0 / 5.0 + 0.0 + 2.0 / 2.0) / 3)  # l / max(p, l) per success
    assert metrics["mean_episode_length"] == pytest.approx(12.0)
    assert metrics["timeouts"] == 0
    assert metrics["stalled_timeouts"] is None  # records from before the field: not counted as zero


def test_timeouts_count_the_episodes_that_neither_arrive_nor_collide_and_which_of_them_stalled():
    base = {"final_distance_m": 1.0, "steps": 300, "path_length_m": 4.0, "travelled_m": 5.0}
    trials = [{**base, "success": True, "collision": False, "stalled": False},
              {**base, "success": False, "collision": True, "stalled": False},
              {**base, "success": False, "collision": False, "stalled": True},
              {**base, "success": False, "collision": False, "stalled": False}]  # fmt: skip
    metrics = summarize(trials)
    assert (metrics["timeouts"], metrics["stalled_timeouts"]) == (2, 1)


def test_a_robot_turning_in_place_or_circling_stalls_and_one_that_travels_does_not():
    steps = STALL_WINDOW_STEPS + 50
    turning = np.zeros((steps, 3))
    turning[:, 2] = np.arange(steps) * 0.4
    angle = np.arange(steps) * 0.3
    circling = np.stack([2 + 0.9 * np.cos(angle), 2 + 0.9 * np.sin(angle), angle], axis=1)  # 0.9 m circle
    driving = np.stack([np.arange(steps) * 0.25, np.zeros(steps), np.zeros(steps)], axis=1)
    wide_circle = circling.copy()
    wide_circle[:, :2] = 2 + 1.2 * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    assert stalled(turning) and stalled(circling)
    assert not stalled(driving) and not stalled(wide_circle)
    assert not stalled(turning[:STALL_WINDOW_STEPS])  # too short to tell


def test_success_interval_is_the_wilson_score_interval():
    assert success_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert success_interval(50, 50) == pytest.approx((0.9287, 1.0), abs=1e-4)
    low, high = success_interval(44, 50)
    assert low < 44 / 50 < high and (low, high) == pytest.approx((0.7619, 0.9438), abs=1e-4)
