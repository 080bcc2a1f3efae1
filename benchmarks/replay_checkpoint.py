"""What saving the replay buffer beside every ``dqn.pt`` costs (``train.save_replay``): the time to dump and to
load a full buffer of the clutter recipe's size, and its size on disk (a measurement, not a test).

    python benchmarks/replay_checkpoint.py [--transitions 50000] [--image-size 64] [--repeats 3] [--dir /tmp]

The transitions have the shapes and dtypes the learner stores (uint8 images and next images, the sub-goal
vector of the memory recipe, one-hot action, reward and flags); their values are random, which costs a dump
the same as real ones. Prints the median and the range over the repeats.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import torch
from tensordict import TensorDict
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

from abn_torchrl.data import load_replay, save_replay

SUBGOAL_SCALARS = 2 + 3 * 4 + 1 + 24  # angle, distance, last 4 actions, stall meter, 24-bin obstacle memory


def transitions(n: int, size: int) -> TensorDict:
    def image():
        return torch.randint(0, 256, (n, 3, size, size), dtype=torch.uint8)

    flags = {key: torch.zeros(n, 1, dtype=torch.bool) for key in ("done", "terminated", "truncated")}
    return TensorDict({
        "image": image(), "subgoal_features": torch.rand(n, SUBGOAL_SCALARS),
        "action": torch.nn.functional.one_hot(torch.randint(0, 3, (n,)), 3),
        "next": {"image": image(), "subgoal_features": torch.rand(n, SUBGOAL_SCALARS), "reward": torch.randn(n, 1),
                 **flags},
    }, [n])  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--transitions", type=int, default=50000)
    parser.add_argument("--image-size", type=int, default=64)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--dir", type=Path, default=Path(tempfile.gettempdir()))
    args = parser.parse_args()

    def fresh() -> TensorDictReplayBuffer:
        return TensorDictReplayBuffer(storage=LazyTensorStorage(args.transitions), batch_size=64)

    source = fresh()
    for start in range(0, args.transitions, 5000):
        source.extend(transitions(min(5000, args.transitions - start), args.image_size))
    with tempfile.TemporaryDirectory(dir=args.dir) as scratch:
        directory = Path(scratch) / "replay_buffer"
        dumps, loads = [], []
        for _ in range(args.repeats):
            started = time.perf_counter()
            save_replay(source, directory, frames=args.transitions)
            dumps.append(time.perf_counter() - started)
            target = fresh()
            started = time.perf_counter()
            load_replay(target, directory, frames=args.transitions)
            loads.append(time.perf_counter() - started)
            assert len(target) == len(source)
        size = sum(p.stat().st_size for p in directory.rglob("*") if p.is_file())
    print(f"{args.transitions} transitions, {args.image_size} px: {size / 1e9:.2f} GB on disk")
    for name, times in (("save", dumps), ("load", loads)):
        print(f"{name}: median {statistics.median(times):.2f} s (range {min(times):.2f}-{max(times):.2f}, "
              f"{args.repeats} repeats)")  # fmt: skip


if __name__ == "__main__":
    main()
