"""What the agents had seen of the clutter item they hit (a measurement, not a test).

    python benchmarks/crash_views.py [NAME=]CHECKPOINT... [--episodes 50] [--seed 2000000] [--out DIR]

Every agent drives the held-out episodes of Table I's seen column once, as ``python -m abn_torchrl.evaluate`` runs
them (``passing_margin.agent_env``). A crash leaves the robot where it was, so each trial that ends in a clutter
collision is looked at from the pose of its last decision:

- the hit item: the clutter item whose footprint comes nearest the forward step's sweep (every 5 cm, as the env
  checks), and the contact bearing: at the first swept point that touches it, the direction to the item's nearest
  point (against the gradient of its distance), relative to the heading, positive left;
- the camera: whether the item has pixels in the view of that pose, and in how many of the 5 views before it;
- the obstacle memory (agents with ``env.obstacle_memory``): the decision's scan, which holds the earlier views
  only, in the bin of the item's nearest point, as a distance; it "held the item" within 0.25 m of the item's true
  distance from the robot centre.

Writes ``crash_views.md`` (per agent: the share of crashes with the item in the last view, the gap between the
robot's disc and the item before the crashing step, the contact bearings, the share outside the camera's horizontal
field of view, and whether the memory held the item) and ``crash_views.json`` (every crash) to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf
from passing_margin import agent_env, evaluate_config
from torchrl.envs.utils import ExplorationType, set_exploration_type
from tqdm import tqdm

from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import base_env, rollout_episode, trajectory_poses
from abn_torchrl.evaluate import agent_name
from abn_torchrl.scene.layout import items_footprints

EARLIER_VIEWS = 5
MEMORY_HELD_M = 0.25  # the memory "held" the item if its bin reads a distance within this of the item's


def nearest_bearing(footprint, point: np.ndarray, yaw: float) -> float:
    """The direction (rad from ``yaw``, positive left) from ``point`` to the nearest point of ``footprint``: against
    the gradient of its distance field (central differences of 1 mm)."""
    step = 1e-3
    gradient = [(footprint.clearance(point + d)[0] - footprint.clearance(point - d)[0]) / (2 * step)
                for d in (np.array([step, 0.0]), np.array([0.0, step]))]  # fmt: skip
    return math.remainder(math.atan2(-gradient[1], -gradient[0]) - yaw, 2 * math.pi)


def contact(core, pose: np.ndarray) -> dict:
    """The clutter item that a forward step from ``pose`` hits (its index), the contact bearing at the first swept
    point that touches it, and, from ``pose``, the item's distance and bearing."""
    cfg = core.config
    x, y, yaw = pose
    target = [x + cfg.forward_step * math.cos(yaw), y + cfg.forward_step * math.sin(yaw)]
    swept = np.linspace([x, y], target, max(2, math.ceil(cfg.forward_step / 0.05) + 1))
    items = [items_footprints((item,), cfg.robot_height) for item in core.episode.world.layout.clutter]
    clearances = np.stack([item.clearance(swept) for item in items])  # (items, points)
    hit = int(clearances.min(axis=1).argmin())
    touching = swept[int(np.argmax(clearances[hit] < cfg.robot_radius))]
    return {"hit": hit, "contact_bearing": nearest_bearing(items[hit], touching, yaw),
            "item_bearing": nearest_bearing(items[hit], swept[0], yaw),
            "item_distance_m": float(clearances[hit, 0])}  # fmt: skip


def memory_distance(scan: np.ndarray, bearing: float, range_m: float) -> float:
    """The remembered distance in the scan's bin of ``bearing`` (inf if the bin is empty): the first bin lies behind
    the robot (``envs.obstacle_memory``)."""
    bins = len(scan)
    index = min(int((bearing + math.pi) % (2 * math.pi) * bins / (2 * math.pi)), bins - 1)
    return math.inf if scan[index] <= 0 else float((1.0 - scan[index]) * range_m)


def crashes(env_cfg, policy, seeds: range, desc: str) -> list[dict]:
    """Per trial that ends in a clutter collision: what the agent had seen of the hit item."""
    env = make_env(OmegaConf.to_container(env_cfg, resolve=True))
    nav = base_env(env)
    core, found = nav.core, []
    half_fov = math.radians(env_cfg.camera_fov_deg) / 2
    with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
        for seed in tqdm(seeds, desc=desc, unit="trial"):
            rollout = rollout_episode(env, policy, seed)
            if not (bool(rollout["next", "collision"][-1]) and core.collided_with_clutter):
                continue
            poses = trajectory_poses(rollout)[:-1]  # the decisions' poses; the last one is the crash's
            touch = contact(core, poses[-1])
            entity = core.renderer.clutter_entity_ids[touch["hit"]]
            views = poses[-1 - EARLIER_VIEWS :]
            pixels = [int((core.renderer.entity_view(tuple(p))[0] == entity).sum()) for p in views]
            bearing = touch["contact_bearing"]
            record = {"seed": seed, "layout": nav.episode.world.layout.name, "steps": len(rollout),
                      "item": core.episode.world.layout.clutter[touch["hit"]].kind,
                      "contact_bearing_deg": math.degrees(bearing), "outside_fov": abs(bearing) > half_fov,
                      "item_distance_m": touch["item_distance_m"],
                      "gap_m": touch["item_distance_m"] - core.config.robot_radius,
                      "item_bearing_deg": math.degrees(touch["item_bearing"]), "pixels_in_last_view": pixels[-1],
                      "earlier_views_with_item": sum(p > 0 for p in pixels[:-1])}  # fmt: skip
            if "obstacle_scan" in rollout:
                scan = rollout["obstacle_scan"][-1].numpy()
                remembered = memory_distance(scan, touch["item_bearing"], env_cfg.obstacle_memory_range)
                record |= {"memory_distance_m": remembered,
                           "memory_held_item": abs(remembered - touch["item_distance_m"]) <= MEMORY_HELD_M}  # fmt: skip
            found.append(record)
    env.close()
    return found


def share(values: list) -> str:
    """The share of true ``values``, or "-" for none (e.g. an agent without the obstacle memory)."""
    return f"{np.mean(values):.2f}" if values else "-"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoints", nargs="+", help="[NAME=]PATH of dqn checkpoints")
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, help="first episode seed (default: evaluate's)")
    parser.add_argument("--out", type=Path, default=Path("outputs/benchmarks/crash_views"))
    args = parser.parse_args()
    cfg, seeds = evaluate_config(args.seed, args.episodes)
    results = {}
    for spec in args.checkpoints:
        name, checkpoint = spec.split("=", 1) if "=" in spec else (agent_name(spec), spec)
        env_cfg, actor = agent_env(cfg, checkpoint)
        results[name] = {"checkpoint": checkpoint, "crashes": crashes(env_cfg, actor, seeds, name)}
    lines = [f"What the agents had seen of the clutter item they hit: seen homes, episodes {seeds.start}-"
             f"{seeds.stop - 1}, on {platform.node()}. Contact bearing: from the heading, positive left.", "",
             "| agent | clutter crashes | item in the last view | in >= 1 of the 5 views before "
             "| gap before the step: median [cm] | \\|contact bearing\\|: median [deg] "
             "| contact outside the camera's view | memory held the item |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for name, r in results.items():
        found = r["crashes"]
        in_view = share([c["pixels_in_last_view"] > 0 for c in found])
        seen_before = share([c["earlier_views_with_item"] > 0 for c in found])
        held = share([c["memory_held_item"] for c in found if "memory_held_item" in c])
        gap = f"{100 * np.median([c['gap_m'] for c in found]):.1f}" if found else "-"
        median = f"{np.median([abs(c['contact_bearing_deg']) for c in found]):.0f}" if found else "-"
        lines.append(f"| {name} | {len(found)} | {in_view} | {seen_before} | {gap} | {median} | "
                     f"{share([c['outside_fov'] for c in found])} | {held} |")  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "crash_views.md").write_text("\n".join(lines) + "\n")
    (args.out / "crash_views.json").write_text(json.dumps({"machine": platform.node(), "agents": results}, indent=1))
    print("\n".join(lines) + f"\n\nwritten to {args.out}")


if __name__ == "__main__":
    main()
