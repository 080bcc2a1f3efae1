"""What an attention map keeps when its branch is re-initialised (a measurement, not a test): on states of greedy
episodes of a DQN, the Spearman correlation of the trained branch's map, the re-initialised branch's map and the
channel mean of the DQN features the branch reads (no branch at all).

    python benchmarks/sanity_inheritance.py DQN BRANCH [--episodes 8] [--steps 40] [--states 200] [--seed 5000000]
                                            [--reinit-seeds 10]

The sanity check (``python -m abn_torchrl.explain``) asks the first pair to be near 0. Where the re-initialised
map also follows the feature mean, what survives the re-initialisation is the trunk's structure, not the
branch's. Episodes from ``--seed`` on: by default those the explanation study draws its states from
(``seeds.explain``), the states its sanity check uses. The re-initialisation is drawn ``--reinit-seeds`` times
(torch seeds 0, 1, ...), as the study's ``explain.sanity.draws`` does; the feature-mean correlations are printed
for the first draw.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch
from omegaconf import OmegaConf

from abn_torchrl.agents import load_branch, load_dqn, load_dqn_network
from abn_torchrl.envs import make_env
from abn_torchrl.explain.sanity import feature_mean_maps, redrawn_branch_correlations, reinitialised, spearman_per_map
from abn_torchrl.modules import ExplainedQNetwork


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dqn")
    parser.add_argument("branch")
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--steps", type=int, default=40, help="at most this many states per episode")
    parser.add_argument("--states", type=int, default=200)
    parser.add_argument("--seed", type=int, default=5_000_000)
    parser.add_argument("--reinit-seeds", type=int, default=10)
    args = parser.parse_args()
    torch.set_num_threads(1)
    dqn, cfg = load_dqn_network(args.dqn)
    actor, _ = load_dqn(args.dqn)
    branch = load_branch(args.branch, dqn)
    env = make_env(OmegaConf.to_container(cfg.env, resolve=True), seed=args.seed)
    images, subgoals = [], []
    for episode in range(args.episodes):
        env.set_seed(args.seed + episode)
        rollout = env.rollout(args.steps, actor, break_when_any_done=True)
        images.append(rollout["image"])
        subgoals.append(rollout["subgoal_features"])
    images, subgoals = torch.cat(images)[: args.states], torch.cat(subgoals)[: args.states]
    with torch.no_grad():
        trained = ExplainedQNetwork(dqn, branch).eval()(images, subgoals)[-1]
    draws = redrawn_branch_correlations(dqn, branch, trained, images, subgoals, list(range(args.reinit_seeds)))
    with torch.no_grad():
        first_draw = ExplainedQNetwork(dqn, reinitialised(branch, 0)).eval()(images, subgoals)[-1]
    feature_mean = feature_mean_maps(dqn, images, subgoals)
    last = args.seed + args.episodes - 1
    print(f"{len(images)} states of {args.episodes} greedy episodes (seeds {args.seed}-{last})")
    for name, a, b in (("trained branch vs feature mean", trained, feature_mean),
                       ("re-initialised branch (draw 0) vs feature mean", first_draw, feature_mean)):  # fmt: skip
        rho = spearman_per_map(a, b)
        print(f"{name}: mean rho {rho.mean():.3f}, mean |rho| {np.abs(rho).mean():.3f}")
    means = np.array([rho.mean() for rho in draws])
    absolute = np.array([np.abs(rho).mean() for rho in draws])
    signed = " ".join(f"{m:+.2f}" for m in means)
    print(f"trained vs re-initialised over {args.reinit_seeds} draws: mean rho {signed}; mean |rho| median "
          f"{np.median(absolute):.3f}, range {absolute.min():.3f}-{absolute.max():.3f}")  # fmt: skip


if __name__ == "__main__":
    main()
