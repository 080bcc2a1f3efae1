"""Navigation trials and their metrics (the paper's Table I, plus SPL, episode length and how the failures end)."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np
from tensordict import TensorDictBase
from torchrl.envs import EnvBase

from abn_torchrl.envs.home_nav import HomeNavEnv


def success_interval(successes: int, trials: int) -> tuple[float, float]:
    """Wilson score 95 % interval of a rate (scipy's ``binomtest``): honest at 0 or N of few trials."""
    from scipy.stats import binomtest  # here, not with the module: scipy.stats adds ~1 s to every worker's start

    ci = binomtest(successes, trials).proportion_ci(confidence_level=0.95, method="wilson")
    return float(ci.low), float(ci.high)


def base_env(env: EnvBase) -> HomeNavEnv:
    """The :class:`HomeNavEnv` under any transforms."""
    while not isinstance(env, HomeNavEnv):
        env = env.base_env
    return env


def rollout_episode(env: EnvBase, policy: Callable[[TensorDictBase], TensorDictBase] | None, seed: int):
    """Reset ``env`` to the episode seeded ``seed`` and run ``policy`` until the episode ends."""
    env.set_seed(seed)
    return env.rollout(base_env(env).config.max_steps, policy, break_when_any_done=True)


STALL_WINDOW_STEPS = 100  # a time-out is "stalled" when its last 100 positions ...
STALL_RADIUS_M = 1.0  # ... all lie within 1 m of their centroid: the robot turns in place or circles


def stalled(poses: np.ndarray) -> bool:
    """Whether the last ``STALL_WINDOW_STEPS`` positions of ``poses`` (T, 3) stay within ``STALL_RADIUS_M``
    of their centroid (False for an episode shorter than the window)."""
    if len(poses) <= STALL_WINDOW_STEPS:
        return False
    tail = poses[-STALL_WINDOW_STEPS:, :2]
    return bool(np.linalg.norm(tail - tail.mean(axis=0), axis=1).max() <= STALL_RADIUS_M)


def trajectory_poses(rollout: TensorDictBase) -> np.ndarray:
    """Poses (T + 1, 3) of a rollout: every step's start and the last step's end."""
    return np.concatenate([rollout["pose"].numpy(), rollout["next", "pose"][-1:].numpy()])


def trial_record(env: EnvBase, rollout: TensorDictBase, seed: int) -> dict:
    """Outcome and trajectory of the episode ``env`` just ran as ``rollout``."""
    episode = base_env(env).episode
    poses = trajectory_poses(rollout)
    travelled = float(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1).sum())
    success, collision = bool(rollout["next", "success"][-1]), bool(rollout["next", "collision"].any())
    return {
        "seed": seed,
        "layout": episode.world.layout.name,
        "success": success,
        "collision": collision,
        "stalled": not success and not collision and stalled(poses),
        "clutter_collision": collision and base_env(env).core.collided_with_clutter,
        "final_distance_m": float(rollout["next", "goal_distance"][-1]),
        "steps": len(rollout),
        "path_length_m": float(np.linalg.norm(np.diff(episode.path, axis=0), axis=1).sum()),
        "travelled_m": travelled,
        "return": float(rollout["next", "reward"].sum()),
        "trajectory": poses.tolist(),
    }


def run_trial(env: EnvBase, policy: Callable[[TensorDictBase], TensorDictBase] | None, seed: int) -> dict:
    """One episode from the episode seeded ``seed``; returns its outcome and trajectory."""
    return trial_record(env, rollout_episode(env, policy, seed), seed)


def run_trials(env: EnvBase, policy, seeds: Iterable[int]) -> list[dict]:
    return [run_trial(env, policy, seed) for seed in seeds]


def summarize(trials: list[dict]) -> dict:
    """successes / N, mean final distance to the goal, collisions (and how many with unmapped
    clutter), time-outs (and how many :func:`stalled`; None for trials recorded before that field), SPL
    (Anderson et al. 2018, with the RRT* path as the shortest path) and mean episode length."""
    n = len(trials)
    timeouts = [t for t in trials if not t["success"] and not t["collision"]]
    spl = [t["success"] * t["path_length_m"] / max(t["path_length_m"], t["travelled_m"], 1e-9) for t in trials]
    return {
        "trials": n,
        "successes": sum(t["success"] for t in trials),
        "success_rate": sum(t["success"] for t in trials) / n if n else math.nan,
        "mean_final_distance_m": float(np.mean([t["final_distance_m"] for t in trials])) if n else math.nan,
        "collisions": sum(t["collision"] for t in trials),
        "clutter_collisions": sum(t.get("clutter_collision", False) for t in trials),
        "timeouts": len(timeouts),
        "stalled_timeouts": sum(t["stalled"] for t in timeouts) if all("stalled" in t for t in trials) else None,
        "spl": float(np.mean(spl)) if n else math.nan,
        "mean_episode_length": float(np.mean([t["steps"] for t in trials])) if n else math.nan,
    }
