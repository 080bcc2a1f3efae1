"""Fuzz the task (a benchmark, not a test): random steps across procedural homes with clutter must
never put the robot inside an obstacle and never raise; reports steps/s and resets/s.

    python benchmarks/fuzz_clutter.py [--steps 100000] [--homes 20] [--render]

Without ``--render`` no camera is drawn (the dynamics, planning and clutter placement are what is
fuzzed); with it the semantic camera renders every step too.
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from tqdm import tqdm

from abn_torchrl.envs.core import HomeNavConfig, HomeNavCore

CLUTTER = {"min_count": 1, "max_count": 3, "blocking": 1}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--homes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--render", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        generator = Path(folder) / "fuzz_homes.yaml"
        generator.write_text(yaml.safe_dump({"generator": "procedural", "name": "fuzz", "seed": 12345,
                                             "pool_size": args.homes}))  # fmt: skip
        config = HomeNavConfig(layout=(str(generator),), sensors=("semantic",) if args.render else (),
                               clutter=CLUTTER, max_steps=300)  # fmt: skip
        core = HomeNavCore(config, seed=args.seed)
    rng = np.random.default_rng(args.seed)
    inside, errors, resets, homes = 0, [], 0, set()
    start = time.perf_counter()
    core.reset()
    for step in tqdm(range(args.steps), desc="fuzz", unit="step", mininterval=2):
        try:
            out = core.step(int(rng.choice(3, p=[0.6, 0.2, 0.2])))
            if not core.is_free(*core.pose[:2]):
                inside += 1
            if out["done"][0]:
                core.reset()
                resets += 1
                homes.add(core.episode.world.layout.name)
        except Exception as err:  # counted and reported: the fuzz's finding
            errors.append(f"step {step}: {type(err).__name__}: {err}")
            core.reset()
    elapsed = time.perf_counter() - start
    camera = "on" if args.render else "off"
    print(f"machine: {platform.node()} ({platform.processor() or platform.machine()}), camera {camera}")
    print(f"{args.steps} random steps, {resets} episodes in {len(homes)} of {args.homes} procedural homes with clutter")
    print(f"poses inside an obstacle: {inside}; exceptions: {len(errors)}")
    print(f"{args.steps / elapsed:.0f} steps/s, {resets / elapsed:.1f} resets/s ({elapsed:.0f} s, resets included)")
    for error in errors[:5]:
        print("  ", error)


if __name__ == "__main__":
    main()
