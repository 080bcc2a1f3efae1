"""What a greedy DQN does in its stalled time-outs (a measurement, not a test): replays the trials that an
evaluation marked ``stalled`` with the same checkpoint and episode seeds, and prints each one's last actions.

    python benchmarks/stall_actions.py CHECKPOINT NAVIGATION_JSON [--agent NAME] [--per-column 4] [--last 60]
                                        [--successes 0]

``NAVIGATION_JSON`` is the ``navigation.json`` that ``python -m abn_torchrl.evaluate checkpoint=CHECKPOINT`` wrote
(``--agent``: its rows of that agent, when it holds several).
The seen and unseen columns replay in the checkpoint's own env config with the evaluate app's task (``TASK_KEYS``:
the clutter, the sub-goal tracking and ``collision_margin`` 0, whatever the checkpoint trained with) and the
column's homes; the real column is skipped. F = forward, L = turn left,
R = turn right; the replayed trial must end as the evaluation's did, or the script says so. For each stall it also
says where the robot was stuck: the centre of its last 100 positions, the nearest clutter item's distance from
there, and what lies on the straight line from there to the sub-goal it was tracking at the end (clutter, the
home's walls or furniture, or nothing); and that sub-goal's reach (how far from it the robot fits: 0 unless an
item covers it) and how far outside the radius that passes it (``subgoal_radius`` plus the reach) the robot's last
100 positions stayed at their closest. Counts of the three lines and of covered sub-goals close each column.
"""

from __future__ import annotations

import argparse
import collections
import json
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from abn_torchrl.agents import load_dqn
from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import STALL_WINDOW_STEPS, base_env, rollout_episode, stalled, trajectory_poses
from abn_torchrl.evaluate import env_overrides, evaluation_config
from abn_torchrl.modules import carry_recurrent_state

ACTION_LETTERS = "FLR"
COVERED_M = 0.05  # a sub-goal with at least this reach is covered by an item (2 grid cells)
NEAR_PASS_M = 0.10  # a stall this close to a sub-goal's passing radius missed it by less than half a forward step


def line_crosses(episode, radius: float, start: np.ndarray, end: np.ndarray) -> str:
    """What the straight line from ``start`` to ``end`` comes nearer than ``radius`` to: ``clutter``, ``home``
    (walls or furniture) or nothing (``clear``)."""
    line = np.linspace(start, end, max(2, int(np.linalg.norm(end - start) / 0.02) + 1))
    if (episode.world.clutter_clearance(line) < radius).any():
        return "clutter"
    return "home" if (episode.home.clearance(line) < radius).any() else "clear"


def stuck_place(env, poses: np.ndarray) -> tuple[np.ndarray, float, str, float]:
    """For the episode ``env`` just ran with ``poses`` (T + 1, 3): the centre of its last positions, the nearest
    clutter item's distance from it, what the straight line from it to the current sub-goal crosses
    (:func:`line_crosses`) and that sub-goal's distance."""
    core = base_env(env).core
    centre = poses[-STALL_WINDOW_STEPS:, :2].mean(axis=0)
    subgoal = np.asarray(core.progress.subgoal, dtype=np.float64)
    crosses = line_crosses(core.episode, core.config.robot_radius, centre, subgoal)
    clutter_m = float(core.episode.world.clutter_clearance(centre[None])[0])
    return centre, clutter_m, crosses, float(np.linalg.norm(subgoal - centre))


def pass_shortfall(env, poses: np.ndarray) -> tuple[float, float]:
    """For the episode ``env`` just ran with ``poses``: the current sub-goal's reach, and how far outside the radius
    that passes it the closest of the last ``STALL_WINDOW_STEPS`` positions stayed (negative: inside)."""
    core = base_env(env).core
    radius = float(core.progress.radii[core.progress.index])
    closest = np.linalg.norm(poses[-STALL_WINDOW_STEPS:, :2] - core.progress.subgoal, axis=1).min()
    return radius - core.config.subgoal_radius, float(closest) - radius


def blocked_share(env, rollout, near_m: float) -> tuple[int, int]:
    """Of the steps of the episode ``env`` just ran as ``rollout`` that began within ``near_m`` of clutter, how
    many had clutter on the straight line to their sub-goal, and how many there were."""
    core = base_env(env).core
    poses, subgoals = rollout["pose"].numpy().astype(np.float64), rollout["subgoal"].numpy().astype(np.float64)
    heading = poses[:, 2] + subgoals[:, 0]  # the sub-goal's bearing in the world frame, then its position
    targets = poses[:, :2] + subgoals[:, 1:2] * np.stack([np.cos(heading), np.sin(heading)], axis=1)
    near = core.episode.world.clutter_clearance(poses[:, :2]) < near_m
    radius = core.config.robot_radius
    starts, ends = poses[near, :2], targets[near]
    blocked = sum(line_crosses(core.episode, radius, a, b) == "clutter" for a, b in zip(starts, ends, strict=True))
    return blocked, int(near.sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkpoint")
    parser.add_argument("navigation_json")
    parser.add_argument("--agent", help="the rows of this agent (needed when the file holds several)")
    parser.add_argument("--per-column", type=int, default=4, help="stalled trials replayed per column")
    parser.add_argument("--last", type=int, default=60, help="actions printed per trial")
    parser.add_argument("--successes", type=int, default=0,
                        help="successful trials replayed per column, for the share of their steps near clutter "
                             "whose line to the sub-goal crosses it")  # fmt: skip
    args = parser.parse_args()

    policy, cfg = load_dqn(args.checkpoint)
    task = env_overrides(evaluation_config())
    rows = json.loads(Path(args.navigation_json).read_text())
    agents = sorted({row["agent"] for row in rows})
    if (args.agent is None and len(agents) > 1) or args.agent not in (None, *agents):
        parser.error(f"--agent: choose one of {agents}")
    for column in rows:
        if column["column"] == "real" or args.agent not in (None, column["agent"]):
            continue
        env_cfg = OmegaConf.merge(cfg.env, task, {"layout": column["layouts"]})
        env = make_env(OmegaConf.to_container(env_cfg, resolve=True))
        env = carry_recurrent_state(env, policy)
        stalls = [t for t in column["trials_detail"] if t.get("stalled")][: args.per_column]
        print(f"{column['column']}: {column['stalled_timeouts']} of {column['timeouts']} time-outs stalled")
        lines_to_subgoal, stuck_clutter_m, shortfalls = collections.Counter(), [], []
        for trial in stalls:
            with torch.no_grad():
                rollout = rollout_episode(env, policy, trial["seed"])
            actions = rollout["action"].argmax(-1) if rollout["action"].ndim > 1 else rollout["action"]
            tail = "".join(ACTION_LETTERS[a] for a in actions[-args.last :].tolist())
            counts = collections.Counter(ACTION_LETTERS[a] for a in actions[-100:].tolist())
            poses = trajectory_poses(rollout)
            same = len(rollout) == trial["steps"] and stalled(poses)
            centre, clutter_m, crosses, subgoal_m = stuck_place(env, poses)
            reach, short = pass_shortfall(env, poses)
            lines_to_subgoal[crosses] += 1
            stuck_clutter_m.append(clutter_m)
            shortfalls += [short] if reach >= COVERED_M else []
            print(f"  {trial['layout']} seed {trial['seed']}: {tail}  last 100 {dict(counts)}"
                  f"{'' if same else '  (replay differs from the evaluation)'}")  # fmt: skip
            print(f"    stuck at ({centre[0]:.2f}, {centre[1]:.2f}): nearest clutter {clutter_m:.2f} m, the sub-goal "
                  f"{subgoal_m:.2f} m away, the line to it {crosses}; its reach {reach:.2f} m, the closest of the "
                  f"last {STALL_WINDOW_STEPS} positions {short:.2f} m outside the radius that passes it")  # fmt: skip
        print(f"  the line from where it was stuck to its sub-goal: {dict(lines_to_subgoal)}")
        print(f"  stuck at a sub-goal an item covers (reach >= {COVERED_M} m): {len(shortfalls)} of {len(stalls)}, "
              f"{sum(s <= NEAR_PASS_M for s in shortfalls)} of them within {NEAR_PASS_M} m of passing it")  # fmt: skip
        nearest = max(stuck_clutter_m, default=2.0)
        blocked, steps = 0, 0
        successes = [t for t in column["trials_detail"] if t["success"]][: args.successes]
        for trial in successes:
            with torch.no_grad():
                counts = blocked_share(env, rollout_episode(env, policy, trial["seed"]), nearest)
            blocked, steps = blocked + counts[0], steps + counts[1]
        if steps:
            print(
                f"  beside it, {len(successes)} successful trials: of their {steps} steps within {nearest:.2f} m of "
                f"clutter (the farthest a stall was), {blocked / steps:.2f} had clutter on the line to the sub-goal"
            )


if __name__ == "__main__":
    main()
