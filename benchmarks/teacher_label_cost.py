"""What ``train.teacher_labels`` costs the collectors, side by side in one run: steps/s of the clutter recipe's
training env (``preset=clutter`` with the obstacle memory and the stall meter) with random actions, without and
with the geodesic teacher's label on every state (an entity-id render per step, a Dijkstra per new sighting).

    python benchmarks/teacher_label_cost.py [--steps 2000] [--repeats 5]

Every number is a median over ``--repeats`` timed runs, taken in turns so that both see the same machine load.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np
import torch
from omegaconf import OmegaConf

from abn_torchrl.config import compose_app
from abn_torchrl.train_dqn import make_training_env

RECIPE = ["preset=clutter", "env.obstacle_memory=24", "model.subgoal_channels=16", "env.stall_meter=32"]


def steps_per_second(env, steps: int, rng: np.random.Generator) -> float:
    """``env.step`` with random actions (resets excluded from the timing)."""
    state, elapsed = env.reset(), 0.0
    for action in rng.integers(0, 3, size=steps):
        state["action"] = torch.tensor(int(action))
        start = time.perf_counter()
        state = env.step(state)["next"]
        elapsed += time.perf_counter() - start
        if state["done"].item():
            state = env.reset()
    return steps / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=2000, help="steps per timed run")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    torch.set_num_threads(1)
    env_cfg = OmegaConf.to_container(compose_app("train_dqn", RECIPE).env, resolve=True)
    envs = {labels: make_training_env(env_cfg, teacher_labels=labels, seed=0) for labels in (False, True)}
    rng = np.random.default_rng(0)
    for env in envs.values():
        steps_per_second(env, 200, rng)  # warm-up: the first scenes
    runs = {False: [], True: []}
    for _ in range(args.repeats):
        for labels, env in envs.items():
            runs[labels].append(steps_per_second(env, args.steps, rng))
    plain, labelled = statistics.median(runs[False]), statistics.median(runs[True])
    print("\n".join([
        f"Measured {time.strftime('%Y-%m-%d')} on {platform.node()} ({platform.machine()}), torch threads 1, the "
        f"clutter recipe's training env, {args.steps} random steps x {args.repeats} repeats (medians).",
        "",
        "| training env | steps/s (median) | runs |",
        "|---|---:|---|",
        *(f"| {'with' if labels else 'without'} teacher labels | {statistics.median(rates):.0f} | "
          f"{', '.join(f'{r:.0f}' for r in rates)} |" for labels, rates in runs.items()),
        "",
        f"- with / without: **{labelled / plain:.2f}**",
    ]))  # fmt: skip


if __name__ == "__main__":
    main()
