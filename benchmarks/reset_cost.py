"""Reset cost, side by side in one run: a hand-made home without and with clutter, and the training
homes (the procedural pool plus the seen homes) with clutter, with the Euclidean and the geodesic
progress reward, against the cost of rendered steps; and the geodesic field of one sub-goal (one
Dijkstra, paid on the first forward step towards each sub-goal).

    python benchmarks/reset_cost.py [--resets 60] [--repeats 3]

A reset draws the episode (home, start, goal, RRT*, clutter placement and its reachability check)
and renders the first picture; a new home is rebuilt in place in the one SAPIEN scene. Every home is
visited once before timing (its clearance grid is computed once per process and kept). Medians.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np

from abn_torchrl.envs.core import HomeNavConfig, HomeNavCore
from abn_torchrl.envs.geodesic import GeodesicDistance

CLUTTER = {"min_count": 1, "max_count": 3, "blocking": 1, "lateral_m": 0.3}
SEEN = ("living_room", "living_dining", "bedroom_corridor")
SETUPS = {
    "living_room, no clutter": {"layout": ("living_room",)},
    "living_room, clutter": {"layout": ("living_room",), "clutter": CLUTTER},
    "procedural pool + seen homes, clutter": {"layout": ("procedural", *SEEN), "clutter": CLUTTER},
    "procedural pool + seen homes, clutter, geodesic progress": {
        "layout": ("procedural", *SEEN),
        "clutter": CLUTTER,
        "rewards": {"progress": "geodesic"},
    },
}


def reset_ms(core: HomeNavCore, resets: int) -> float:
    times = []
    for _ in range(resets):
        start = time.perf_counter()
        core.reset()
        times.append(time.perf_counter() - start)
    return 1000 * statistics.median(times)


def step_ms(core: HomeNavCore, steps: int, rng: np.random.Generator) -> float:
    core.reset()
    start = time.perf_counter()
    for action in rng.integers(1, 3, size=steps):  # turns only: never ends the episode
        core.step(int(action))
    return 1000 * (time.perf_counter() - start) / steps


def field_ms(core: HomeNavCore, resets: int) -> float:
    times = []
    for _ in range(resets):
        core.reset()
        episode, home = core.episode, core.episode.world.clearance_map  # the clearance grid with the clutter
        geodesic = GeodesicDistance.from_clearance(home.values, home.xs, home.ys, core.config.robot_radius)
        start = time.perf_counter()
        geodesic.field(episode.subgoals[0], core.config.subgoal_radius)
        times.append(time.perf_counter() - start)
    return 1000 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resets", type=int, default=60)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rows = {}
    for name, options in SETUPS.items():
        core = HomeNavCore(HomeNavConfig(sensors=("semantic",), **options), seed=0)
        for _ in range(2 * len(core.layouts)):  # warm-up: visit the homes, first picture of the scene
            core.reset()
        rows[name] = [reset_ms(core, args.resets) for _ in range(args.repeats)]
        if "step" not in rows:
            rows["step"] = [step_ms(core, 500, np.random.default_rng(0)) for _ in range(args.repeats)]
    rows["geodesic field of one sub-goal (Dijkstra)"] = [field_ms(core, args.resets) for _ in range(args.repeats)]
    step = statistics.median(rows.pop("step"))
    print(f"machine: {platform.node()} ({platform.machine()}), 64x64 semantic camera; a rendered step: {step:.2f} ms")
    print("| reset (or field) | ms (median) | in rendered steps |")
    print("|---|---:|---:|")
    for name, values in rows.items():
        median = statistics.median(values)
        print(f"| {name} | {median:.1f} | {median / step:.0f} |")


if __name__ == "__main__":
    main()
