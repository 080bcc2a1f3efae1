"""Env throughput, side by side in one run: raw SAPIEN render rate (the ceiling), HomeNavEnv steps/s
with the semantic sensor, without and with the obstacle memory (``env.obstacle_memory``), with the memory
for the rgb and depth sensors too, and torchrl collection frames/s with 1 and 2 worker processes.

    python benchmarks/env_throughput.py [--frames 3000] [--repeats 5] [--out docs/performance.md]

Every number is a median over ``--repeats`` timed runs; the ratios compare medians from this run.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from functools import partial

import numpy as np
import torch
from torchrl.collectors import Collector, MultiSyncCollector
from torchrl.envs.utils import RandomPolicy

from abn_torchrl.envs import HomeNavEnv, make_env

ENV_CFG = {"input": "semantic", "layout": ["living_room"], "image_size": 64}
MEMORY_BINS = 24
MEMORY_SENSORS = ("semantic", "rgb", "depth")  # the inputs timed with the memory


def render_rate(env: HomeNavEnv, poses: list[tuple[float, float, float]]) -> float:
    """Frames/s of the bare renderer (same camera, scene and sensor) along recorded poses."""
    start = time.perf_counter()
    for pose in poses:
        env.renderer.render(pose, ("semantic",))
    return len(poses) / (time.perf_counter() - start)


def env_rate(env: HomeNavEnv, n_steps: int, rng: np.random.Generator) -> tuple[float, list]:
    """Steps/s of ``env.step`` with random actions (resets excluded from the timing), and the poses."""
    td = env.reset()
    poses, elapsed = [], 0.0
    for action in rng.integers(0, 3, size=n_steps):
        td["action"] = torch.tensor(int(action))
        start = time.perf_counter()
        td = env.step(td)
        elapsed += time.perf_counter() - start
        poses.append(env.pose)
        td = td["next"]
        if td["done"].item():
            td = env.reset()
    return n_steps / elapsed, poses


def collector_rate(num_workers: int, frames: int) -> float:
    """Frames/s of a torchrl collector with a random policy (start-up excluded)."""
    env_fn = partial(make_env, ENV_CFG)
    spec = env_fn().action_spec
    policy = RandomPolicy(spec)
    frames_per_batch = 200
    if num_workers == 1:
        collector = Collector(
            env_fn, policy, frames_per_batch=frames_per_batch, total_frames=-1, auto_register_policy_transforms=False
        )
    else:
        collector = MultiSyncCollector(
            [env_fn] * num_workers,
            policy,
            frames_per_batch=frames_per_batch,
            total_frames=-1,
            auto_register_policy_transforms=False,
        )
    collected, start = 0, None
    for i, batch in enumerate(collector):
        if i == 1:  # the first batch pays for process and scene start-up
            start, collected = time.perf_counter(), 0
        elif i > 1:
            collected += batch.numel()
        if collected >= frames:
            break
    rate = collected / (time.perf_counter() - start)
    collector.shutdown()
    return rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--frames", type=int, default=3000, help="frames per timed run")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", default=None, help="append the table to this markdown file")
    args = parser.parse_args()
    torch.set_num_threads(1)

    options = {k: v for k, v in ENV_CFG.items() if k != "input"}
    env = HomeNavEnv(**options, sensors=("semantic",), seed=0)
    with_memory = {sensor: HomeNavEnv(**options, sensors=(sensor,), obstacle_memory=MEMORY_BINS, seed=0)
                   for sensor in MEMORY_SENSORS}  # fmt: skip
    rng = np.random.default_rng(0)
    for warm in (env, *with_memory.values()):
        env_rate(warm, 200, rng)  # warm-up: first render of the scene
    render, steps, memory_steps = [], [], {sensor: [] for sensor in MEMORY_SENSORS}
    for _ in range(args.repeats):  # in turns, so that all see the same machine load
        rate, poses = env_rate(env, args.frames, rng)
        steps.append(rate)
        render.append(render_rate(env, poses))
        for sensor, memory_env in with_memory.items():
            memory_steps[sensor].append(env_rate(memory_env, args.frames, rng)[0])
    one = [collector_rate(1, args.frames) for _ in range(args.repeats)]
    two = [collector_rate(2, args.frames) for _ in range(args.repeats)]

    memory_runs = {f"memory_{sensor}": rates for sensor, rates in memory_steps.items()}
    runs = {"render": render, "env": steps, **memory_runs, "c1": one, "c2": two}
    med = {name: statistics.median(v) for name, v in runs.items()}
    listed = {name: ", ".join(f"{v:.0f}" for v in values) for name, values in runs.items()}
    table = "\n".join(
        [
            f"Measured {time.strftime('%Y-%m-%d')} on {platform.machine()}, torch threads 1, "
            f"64x64 semantic camera, living_room, {args.frames} frames x {args.repeats} repeats (medians).",
            "",
            "| measure | frames/s (median) | runs |",
            "|---|---:|---|",
            f"| raw SAPIEN render, same camera and poses | {med['render']:.0f} | {listed['render']} |",
            f"| `HomeNavEnv.step` (semantic) | {med['env']:.0f} | {listed['env']} |",
            *(
                f"| `HomeNavEnv.step` ({sensor}, memory {MEMORY_BINS} bins) | {med[f'memory_{sensor}']:.0f} | "
                f"{listed[f'memory_{sensor}']} |"
                for sensor in MEMORY_SENSORS
            ),
            f"| torchrl `Collector`, 1 process | {med['c1']:.0f} | {listed['c1']} |",
            f"| torchrl `MultiSyncCollector`, 2 workers | {med['c2']:.0f} | {listed['c2']} |",
            "",
            f"- env steps/s / raw render rate: **{med['env'] / med['render']:.2f}** (target >= 0.8)",
            f"- env steps/s with the obstacle memory / without: **{med['memory_semantic'] / med['env']:.2f}**",
            *(
                f"- {sensor} / semantic steps/s, both with the memory: "
                f"**{med[f'memory_{sensor}'] / med['memory_semantic']:.2f}**"
                for sensor in MEMORY_SENSORS[1:]
            ),
            f"- 2 workers / 1 process: **{med['c2'] / med['c1']:.2f}** (target >= 1.7)",
        ]
    )
    print(table)
    if args.out:
        with open(args.out, "a") as f:
            f.write("\n" + table + "\n")


if __name__ == "__main__":
    main()
