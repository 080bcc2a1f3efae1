"""What an optimiser step costs for the one-frame clutter recipe, its recurrent variant and DrQ's image shifts (a
measurement, not a test), side by side in one run.

    python benchmarks/update_cost.py [--steps 300] [--updates 40] [--repeats 5] [--torch-threads 1]

The learners are built from ``train_dqn``'s config (``preset=clutter`` with v25's memory inputs; the recurrent one
adds ``model.recurrent_hidden=128``, sequences of 8; DrQ adds ``train.image_shift=3``), and their replay buffers are
filled from the same random-action rollout of the training env (``--steps`` frames, n-step transitions as in
training). Then, alternating, each runs
``--updates`` optimiser steps (DQNLoss, double DQN, batch 64: 64 transitions or 8 sequences of 8) per repeat; the
table gives the median milliseconds per step over the repeats and the ratio to the one-frame recipe.
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch
from tensordict import TensorDictBase

from abn_torchrl.config import compose_app
from abn_torchrl.modules import recurrent_state_transforms
from abn_torchrl.train_dqn import Learner, make_training_env
from abn_torchrl.transforms.multistep import TRAJ_KEY

RECIPE = ["preset=clutter", "env.obstacle_memory=24", "model.subgoal_channels=16", "env.stall_meter=32"]
VARIANTS = {"one frame (v25)": [], "recurrent (v41)": ["model.recurrent_hidden=128", "train.sequence_length=8",
                                                       "train.sequence_warmup=2"],
            "one frame, DrQ shifts of 3 px": ["train.image_shift=3"]}  # fmt: skip


def filled_learner(overrides: list[str], steps: int) -> Learner:
    """A learner of the recipe with ``overrides`` whose replay holds a random-action rollout of ``steps`` frames."""
    cfg = compose_app("train_dqn", [*RECIPE, *overrides])
    torch.manual_seed(0)
    learner = Learner(cfg)
    env = make_training_env(dict(cfg.env), seed=0, recurrent_state=tuple(recurrent_state_transforms(learner.actor)))
    with torch.no_grad():
        rollout: TensorDictBase = env.rollout(steps, learner.explore, break_when_any_done=False)
    rollout[TRAJ_KEY] = torch.zeros(steps, dtype=torch.long)  # one stream: n-step windows stop at a done
    learner.store(rollout.unsqueeze(0))
    env.close()
    return learner


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=300, help="frames of the rollout that fills each replay")
    parser.add_argument("--updates", type=int, default=40, help="optimiser steps per repeat")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--torch-threads", type=int, default=1, help="train.torch_threads' default")
    args = parser.parse_args()
    torch.set_num_threads(args.torch_threads)
    learners = {name: filled_learner(overrides, args.steps) for name, overrides in VARIANTS.items()}
    times = {name: [] for name in learners}
    for _ in range(args.repeats):
        for name, learner in learners.items():
            started = time.perf_counter()
            learner.update(args.updates)
            times[name].append((time.perf_counter() - started) / args.updates * 1000)
    base = statistics.median(times["one frame (v25)"])
    print("| learner | ms per optimiser step (median) | / one frame |\n|---|---:|---:|")
    for name, values in times.items():
        print(f"| {name} | {statistics.median(values):.1f} | {statistics.median(values) / base:.2f} |")


if __name__ == "__main__":
    main()
