"""What an attention map keeps when its branch is re-initialised (a measurement, not a test): on states of greedy
episodes of a DQN, the Spearman correlation of the trained branch's map, the re-initialised branch's map and the
channel mean of the DQN features the branch reads (no branch at all).

    python benchmarks/sanity_inheritance.py DQN BRANCH [--episodes 8] [--steps 40] [--states 200] [--seed 5000000]
                                            [--reinit-seeds 10]

The sanity check (``python -m abn_torchrl.explain``) asks the first pair to be near 0. Where the re-initialised
map also follows the feature mean, what survives the re-initialisation is the trunk's structure, not the
branch's. Episodes from ``--seed`` on: by default those the explanation study draws its states from
(``seeds.explain``), the states its sanity check uses. The re-initialisation is drawn ``--reinit-seeds`` times
(torch seeds 0, 1, ...): the pairs are printed for the first draw, and the trained-against-re-initialised
correlation for every draw, since the sanity check draws once.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch
from omegaconf import OmegaConf

from abn_torchrl.agents import load_branch, load_dqn, load_dqn_network
from abn_torchrl.envs import make_env
from abn_torchrl.explain.sanity import reinitialised, spearman_per_map
from abn_torchrl.modules import ExplainedQNetwork, upsample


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
        maps = {
            "trained branch": ExplainedQNetwork(dqn, branch).eval()(images, subgoals)[-1],
            "re-initialised branch": ExplainedQNetwork(dqn, reinitialised(branch, 0)).eval()(images, subgoals)[-1],
            "feature mean": upsample(dqn.features(images, subgoals).mean(dim=-3), images.shape[-1]),
        }
    last = args.seed + args.episodes - 1
    print(f"{len(images)} states of {args.episodes} greedy episodes (seeds {args.seed}-{last})")
    names = list(maps)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            rho = spearman_per_map(maps[a], maps[b])
            print(f"{a} vs {b}: mean rho {rho.mean():.3f}, mean |rho| {np.abs(rho).mean():.3f}")
    draws = []
    for reinit_seed in range(args.reinit_seeds):
        with torch.no_grad():
            other = ExplainedQNetwork(dqn, reinitialised(branch, reinit_seed)).eval()(images, subgoals)[-1]
        rho = spearman_per_map(maps["trained branch"], other)
        draws.append((float(rho.mean()), float(np.abs(rho).mean())))
    means, absolute = np.array(draws).T
    signed = " ".join(f"{m:+.2f}" for m in means)
    print(f"trained vs re-initialised over {args.reinit_seeds} draws: mean rho {signed}; mean |rho| median "
          f"{np.median(absolute):.3f}, range {absolute.min():.3f}-{absolute.max():.3f}")  # fmt: skip


if __name__ == "__main__":
    main()
