"""Which attention branch agrees best with a frozen DQN: depth, width, x/y coordinate channels, data size.

    python benchmarks/branch_capacity.py --dqn checkpoints/dqn_semantic_seed1.pt [--variants 32 16,16,16 xy:32]

Collects the distillation states once (``distillation.collect_dataset``, the distill defaults: 20k
states, epsilon 0.05, split by episode), then trains each branch variant with the distill schedule
scaled to ``--epochs`` and prints train and held-out top-1 agreement with the DQN. A variant is the
comma-separated widths of the 3x3 layers; ``xy:`` adds two coordinate channels; ``half:`` trains on
the first half of the training episodes; ``t<T>:`` trains on softmax(Q / T) instead of the argmax
(``AttentionBranchLoss(temperature=T)``). docs/attention.md quotes its results.
"""

from __future__ import annotations

import argparse

import torch
from torch import nn

from abn_torchrl.agents import deployed_env, load_dqn_network
from abn_torchrl.distillation import collect_dataset, split_by_episode
from abn_torchrl.modules import AttentionBranch
from abn_torchrl.objectives import AttentionBranchLoss


class WithCoordinates(nn.Module):
    """An attention branch reading the feature map plus x and y in [-1, 1]."""

    def __init__(self, channels: int, hidden: tuple[int, ...]) -> None:
        super().__init__()
        self.branch = AttentionBranch(channels + 2, 3, hidden)

    def forward(self, features: torch.Tensor):
        h, w = features.shape[-2:]
        ys, xs = torch.meshgrid(torch.linspace(-1, 1, h), torch.linspace(-1, 1, w), indexing="ij")
        return self.branch(torch.cat([features, torch.stack([xs, ys]).expand(len(features), 2, h, w)], 1))


def agreement(branch: nn.Module, data) -> float:
    branch.eval()
    with torch.no_grad():
        logits = torch.cat([branch(chunk["dqn_features"])[0] for chunk in data.split(1024)])
    return float((logits.argmax(-1) == data["action_value"].argmax(-1)).float().mean())


def fit(branch: nn.Module, train, epochs: int, temperature: float = 0.0) -> nn.Module:
    loss = AttentionBranchLoss(branch, temperature)
    optimizer = torch.optim.SGD(loss.parameters(), lr=0.1, momentum=0.9, weight_decay=1e-4)
    schedule = torch.optim.lr_scheduler.MultiStepLR(optimizer, [epochs // 2, 3 * epochs // 4], gamma=0.1)
    for _ in range(epochs):
        branch.train()
        order = torch.randperm(len(train))
        for start in range(0, len(train), 128):
            out = loss(train[order[start : start + 128]])
            optimizer.zero_grad()
            out["loss_attention"].backward()
            optimizer.step()
        schedule.step()
    return branch


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dqn", required=True)
    parser.add_argument("--variants", nargs="+", default=["32", "xy:32", "64", "16,16", "32,32", "16,16,16", "half:32"])
    parser.add_argument("--frames", type=int, default=20000)
    parser.add_argument("--epochs", type=int, default=60)
    parser.add_argument("--seed", type=int, default=31)
    args = parser.parse_args()
    torch.set_num_threads(1)
    dqn, cfg = load_dqn_network(args.dqn)
    data = collect_dataset(dqn, deployed_env(cfg), args.frames, 0.05, args.seed)
    train, val = split_by_episode(data, 0.1, args.seed)
    channels = data["dqn_features"].shape[1]
    print("| branch | train agreement | held-out agreement |\n|---|---:|---:|")
    for variant in args.variants:
        kind, _, widths = variant.rpartition(":")
        hidden = tuple(int(w) for w in widths.split(","))
        torch.manual_seed(0)
        branch = WithCoordinates(channels, hidden) if kind == "xy" else AttentionBranch(channels, 3, hidden)
        subset = train
        if kind == "half":
            episodes = train["collector", "traj_ids"].unique()
            subset = train[torch.isin(train["collector", "traj_ids"], episodes[: len(episodes) // 2])]
        fit(branch, subset, args.epochs, float(kind[1:]) if kind.startswith("t") else 0.0)
        print(f"| `{variant}` | {agreement(branch, subset):.3f} | {agreement(branch, val):.3f} |", flush=True)


if __name__ == "__main__":
    main()
