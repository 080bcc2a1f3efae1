"""Collection frames/s of torchrl's RayCollector against its MultiSyncCollector, side by side in one run.

    python benchmarks/collector_scale.py [--workers 2] [--frames 1280] [--repeats 5] [--address ADDR]

Both collectors run the training setup: ``make_training_env`` (semantic 64x64, living_room, one SAPIEN
scene per worker) under the DQN's epsilon-greedy policy (eps 0.5), ``--frames-per-batch`` frames per
synchronous batch over ``--workers`` workers, and the policy weights pushed after every batch as in
training. Both are built first and kept alive; then timed segments of ``--frames`` frames alternate
between them (the idle one's workers wait for their next request), so a shared, noisy machine affects
both alike. Each number is a median over ``--repeats`` segments. Without ``--address`` Ray starts here
with ``--workers`` CPUs.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from functools import partial

import torch
from omegaconf import OmegaConf
from tensordict.nn import TensorDictSequential
from torchrl.modules import EGreedyModule

from abn_torchrl.agents import build_network
from abn_torchrl.collectors import make_collector, sync_weights
from abn_torchrl.config import compose_app
from abn_torchrl.modules import make_q_actor
from abn_torchrl.train_dqn import make_training_env

ENV_OVERRIDES = ["env.input=semantic", "env.layout=[living_room]", "env.image_size=64"]


def timed_rate(collector, batches, frames: int) -> float:
    """Frames/s over the next ``frames`` frames of ``batches``, pushing the weights after each batch."""
    collected, start = 0, time.perf_counter()
    while collected < frames:
        collected += next(batches).numel()
        sync_weights(collector)
    return collected / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--frames", type=int, default=1280, help="frames per timed segment")
    parser.add_argument("--frames-per-batch", type=int, default=64)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--address", default=None, help="a Ray cluster to join (default: start Ray here)")
    args = parser.parse_args()
    torch.set_num_threads(1)

    cfg = compose_app("train_dqn", ENV_OVERRIDES)
    actor = make_q_actor(build_network(cfg))
    policy = TensorDictSequential(actor, EGreedyModule(actor.spec, eps_init=0.5, eps_end=0.5))
    env_fn = partial(make_training_env, OmegaConf.to_container(cfg.env), 1)
    seeds = [{"seed": i} for i in range(args.workers)]
    ray_cfg = {"address": args.address, "num_cpus": args.workers, "cpus_per_worker": 1, "runtime_env": None,
               "start_timeout_s": 300}  # fmt: skip
    total = args.frames * (args.repeats + 1) * 2
    collectors, batches = {}, {}
    for kind in ("multisync", "ray"):
        collectors[kind] = make_collector(kind, env_fn, policy, seeds, args.frames_per_batch, total, ray_cfg)
        batches[kind] = iter(collectors[kind])
        timed_rate(collectors[kind], batches[kind], args.frames)  # warm-up: start-up and first renders
    rates = {kind: [] for kind in collectors}
    for _ in range(args.repeats):
        for kind in collectors:
            rates[kind].append(timed_rate(collectors[kind], batches[kind], args.frames))
    for collector in collectors.values():
        collector.shutdown()

    med = {kind: statistics.median(values) for kind, values in rates.items()}
    listed = {kind: ", ".join(f"{v:.0f}" for v in values) for kind, values in rates.items()}
    where = f"the Ray cluster at {args.address}" if args.address else f"a local Ray (num_cpus={args.workers})"
    print("\n".join([
        f"Measured {time.strftime('%Y-%m-%d')} on {platform.machine()} ({len(seeds)} workers, {where}), torch "
        f"threads 1, 64x64 semantic, living_room, DQN eps-greedy policy, {args.frames_per_batch} frames per batch, "
        f"{args.frames} frames x {args.repeats} alternating segments (medians).",
        "",
        "| collector | frames/s (median) | segments |",
        "|---|---:|---|",
        f"| torchrl `MultiSyncCollector`, {args.workers} worker processes | {med['multisync']:.0f} | "
        f"{listed['multisync']} |",
        f"| torchrl `RayCollector` (sync), {args.workers} actors | {med['ray']:.0f} | {listed['ray']} |",
        "",
        f"- Ray / multi-process: **{med['ray'] / med['multisync']:.2f}**",
    ]))  # fmt: skip


if __name__ == "__main__":
    main()
