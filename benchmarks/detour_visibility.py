"""How long the clutter stays in view on a detour (a measurement, not a test): the oracle drives round
the clutter on the true map; at each step, is any clutter in the 60-degree camera's view?

    python benchmarks/detour_visibility.py [--episodes 50] [--seed 2000000] [env.camera_fov_deg=120 ...]

A one-frame agent can only react to what it sees. Rows: steps binned by the robot's gap to the
nearest clutter item (centre distance minus the robot radius); columns: the share of those steps
with at least 8 clutter pixels nearer than 1.5 m (camera reliance's test), and the share with
none at all, i.e. the obstacle has left the view while the robot is still beside it.
"""

from __future__ import annotations

import argparse
import platform

import numpy as np
from omegaconf import OmegaConf
from tqdm import tqdm

from abn_torchrl.envs import OracleFollower, make_env
from abn_torchrl.envs.counterfactual import clutter_masks
from abn_torchrl.envs.evaluation import base_env, rollout_episode
from abn_torchrl.evaluate import evaluation_config

BINS_M = (0.0, 0.15, 0.3, 0.6, 1.0)


class Recorder:
    """Wraps the oracle; per step, the robot's gap to the nearest clutter and the clutter pixels in view."""

    def __init__(self, policy, env) -> None:
        self.policy, self.core = policy, base_env(env).core
        self.gaps: list[float] = []
        self.pixels: list[int] = []

    def __call__(self, tensordict):
        world, pose = self.core.episode.world, self.core.pose
        self.gaps.append(float(world.clutter_clearance(np.array(pose[:2]))[0]) - self.core.config.robot_radius)
        self.pixels.append(sum(int(mask.sum()) for mask in clutter_masks(self.core, 1.5)))
        return self.policy(tensordict)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=2_000_000)
    parser.add_argument("overrides", nargs="*", help="env overrides, e.g. env.camera_fov_deg=120")
    args = parser.parse_args()
    cfg = evaluation_config(args.overrides)
    env_cfg = OmegaConf.to_container(OmegaConf.merge(cfg.env, {"layout": list(cfg.homes.seen)}), resolve=True)
    env = make_env(env_cfg)
    recorder = Recorder(OracleFollower(env, base_env(env).config.turn_deg / 2), env)
    successes = 0
    for seed in tqdm(range(args.seed, args.seed + args.episodes), desc="oracle episodes", unit="episode"):
        successes += bool(rollout_episode(env, recorder, seed)["next", "success"][-1])
    gaps, pixels = np.array(recorder.gaps), np.array(recorder.pixels)
    print(f"machine: {platform.node()}; seen homes {list(cfg.homes.seen)}, episodes {args.seed}-"
          f"{args.seed + args.episodes - 1}, camera {cfg.env.camera_fov_deg} deg {args.overrides}: "
          f"oracle {successes}/{args.episodes}, {len(gaps)} steps")  # fmt: skip
    print("| gap to the nearest clutter | steps | clutter in view (>= 8 px, < 1.5 m) | no clutter pixel in view |")
    print("|---|---:|---:|---:|")
    for low, high in zip(BINS_M[:-1], BINS_M[1:], strict=True):
        rows = (gaps >= low) & (gaps < high)
        if rows.any():
            print(f"| {low:.2f}-{high:.2f} m | {rows.sum()} | {np.mean(pixels[rows] >= 8):.2f} | "
                  f"{np.mean(pixels[rows] == 0):.2f} |")  # fmt: skip


if __name__ == "__main__":
    main()
