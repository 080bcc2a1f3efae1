"""How often the stall termination (``train.stall_limit``) ends an exploring episode (a measurement, not a test):
uniformly random actions, as epsilon-greedy plays early in training, in the training env of a preset, per limit.

    python benchmarks/stall_exploration.py [--limits 32 100] [--episodes 100] [--overrides preset=clutter ...]

Prints, per limit, the share of episodes that the stall rule ended, that collided, that reached the goal and that
timed out, and the mean episode length. The same episode seeds and actions for every limit.
"""

from __future__ import annotations

import argparse
import statistics

import torch
from omegaconf import OmegaConf
from tqdm import tqdm

from abn_torchrl.config import compose_app
from abn_torchrl.train_dqn import make_training_env
from abn_torchrl.transforms import ended_by_stall


def outcomes(env_cfg: dict, limit: int, episodes: int, seed: int) -> dict:
    env = make_training_env(env_cfg, 1, limit, -15.0, seed=seed)
    actions = torch.Generator().manual_seed(seed)
    ended = {"stall": 0, "collision": 0, "success": 0, "time-out": 0}
    lengths = []
    for _ in tqdm(range(episodes), desc=f"stall_limit={limit}", unit="episode"):
        td, steps = env.reset(), 0
        while True:
            td["action"] = torch.randint(0, 3, (), generator=actions)
            td = env.step(td)["next"]
            steps += 1
            if td["done"].item():
                break
        if td["success"].item():
            ended["success"] += 1
        elif td["collision"].item():
            ended["collision"] += 1
        else:
            ended["stall" if ended_by_stall(td).item() else "time-out"] += 1
        lengths.append(steps)
    return {key: count / episodes for key, count in ended.items()} | {"mean_length": statistics.mean(lengths)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--limits", type=int, nargs="+", default=[32, 100])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--overrides", nargs="*", default=["preset=clutter", "env.obstacle_memory=24",
                                                            "env.stall_meter=32"])  # fmt: skip
    args = parser.parse_args()
    cfg = compose_app("train_dqn", args.overrides)
    env_cfg = OmegaConf.to_container(cfg.env, resolve=True)
    for limit in args.limits:
        share = outcomes(env_cfg, limit, args.episodes, args.seed)
        ends = ", ".join(f"{key} {value:.2f}" for key, value in share.items() if key != "mean_length")
        print(f"stall_limit={limit}: {ends}; mean length {share['mean_length']:.1f} steps ({args.episodes} episodes "
              "of random actions)")  # fmt: skip


if __name__ == "__main__":
    main()
