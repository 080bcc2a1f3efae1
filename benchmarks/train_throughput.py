"""DQN training throughput, side by side in one run: bare 2-worker collection (random policy, the
ceiling) against ``train_dqn`` with each collector set-up, and where the learner's time goes.

    python benchmarks/train_throughput.py [--frames 8000] [--repeats 3] [--setups multisync:2 multiasync:1 multiasync:2]

A set-up is ``collector:workers``. Each training run is real ``train_dqn.train`` (the quick task: semantic
input, clutter, the default homes) for ``--frames`` frames, updates from 1000 frames on; frames/s
counts the whole loop after the collector started. Medians over ``--repeats`` runs; ratios compare
medians of this run.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time
from functools import partial
from pathlib import Path

import torch
from torchrl.collectors import MultiSyncCollector
from torchrl.envs.utils import RandomPolicy

from abn_torchrl.config import compose_app
from abn_torchrl.train_dqn import make_training_env, train


def config(collector: str, workers: int, frames: int):
    overrides = [f"train.collector={collector}", f"train.num_workers={workers}", f"train.frames={frames}",
                 "train.learning_starts=1000", f"train.eval_every_frames={10 * frames}", "train.eval_episodes=1",
                 f"train.checkpoint_every_frames={10 * frames}"]  # fmt: skip
    return compose_app("train_dqn", overrides)


def bare_rate(frames: int) -> float:
    """Frames/s of a 2-worker MultiSyncCollector with a random policy on the training env (start-up excluded)."""
    env_cfg = dict(config("multisync", 2, frames).env)
    env_fn = partial(make_training_env, env_cfg, 1)
    policy = RandomPolicy(env_fn().action_spec)
    collector = MultiSyncCollector([env_fn] * 2, policy, frames_per_batch=64, total_frames=-1,
                                   auto_register_policy_transforms=False)  # fmt: skip
    batches = iter(collector)
    next(batches)
    start, done = time.perf_counter(), 0
    while done < frames:
        done += next(batches).numel()
    rate = done / (time.perf_counter() - start)
    collector.shutdown()
    return rate


def train_rate(collector: str, workers: int, frames: int) -> tuple[float, dict]:
    with tempfile.TemporaryDirectory() as run_dir:
        summary = train(config(collector, workers, frames), Path(run_dir))
    timing = {key: value / summary["wall_time_s"] for key, value in summary["timing_since_start"].items()}
    return summary["frames"] / summary["wall_time_s"], timing


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=8000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--setups", nargs="+", default=["multisync:2", "multiasync:1", "multiasync:2"])
    args = parser.parse_args()
    torch.set_num_threads(1)
    rates: dict[str, list[float]] = {"bare collection (2 workers)": []}
    shares: dict[str, list[dict]] = {}
    for _ in range(args.repeats):
        rates["bare collection (2 workers)"].append(bare_rate(args.frames))
        for setup in args.setups:
            kind, workers = setup.split(":")
            rate, timing = train_rate(kind, int(workers), args.frames)
            rates.setdefault(f"train_dqn {setup}", []).append(rate)
            shares.setdefault(f"train_dqn {setup}", []).append(timing)
    bare = statistics.median(rates["bare collection (2 workers)"])
    print(f"machine: {platform.node()} ({platform.processor() or platform.machine()}), torch {torch.__version__}")
    print("| run | frames/s (median) | x bare collection | learner waiting | learner updating |")
    print("|---|---:|---:|---:|---:|")
    for name, values in rates.items():
        median = statistics.median(values)
        if name in shares:
            wait = statistics.median(s["wait_s"] for s in shares[name])
            update = statistics.median(s["update_s"] for s in shares[name])
            print(f"| {name} | {median:.0f} | {median / bare:.2f} | {wait:.0%} | {update:.0%} |")
        else:
            print(f"| {name} | {median:.0f} | 1.00 | - | - |")
    print(json.dumps({name: [round(v) for v in values] for name, values in rates.items()}))


if __name__ == "__main__":
    main()
