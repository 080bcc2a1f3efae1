"""Cost of explaining: the explained policy (DQN action + attention map in one forward; also without its
two economies, the Q head's and the branch's first convolutions stacked into one, and the branch's batch norms
folded into its convolutions), then one map and 64 maps of every saliency method, each against the plain DQN
forward of the same batch, side by side in one run. The policy variants are timed in turns, call by call, so
that a change in the machine's load moves them alike.

    python benchmarks/explain_cost.py [--dqn checkpoints/dqn_semantic.pt --branch checkpoints/attention_semantic.pt]

Without checkpoints it times freshly initialised networks of the sizes of the committed agents (the cost
does not depend on the weights). Prints medians over ``--repeats`` timed calls (fewer for the slow methods)
and their ratios.
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule

from abn_torchrl.explain.saliency import METHODS, make_saliency
from abn_torchrl.modules import AttentionBranch, ExplainedQNetwork, NavQNetwork, make_explained_policy, make_q_actor
from abn_torchrl.modules.attention_branch import EXPLAINED_OUT_KEYS

SLOW = ("smoothgrad", "integrated_gradients", "perturbation")


def interleaved_median_ms(fns: dict, repeats: int) -> dict[str, float]:
    """Median time of each function, calling them in turns (after 5 warm-up rounds)."""
    times = {name: [] for name in fns}
    for round_ in range(repeats + 5):
        for name, fn in fns.items():
            start = time.perf_counter()
            fn()
            if round_ >= 5:
                times[name].append(time.perf_counter() - start)
    return {name: statistics.median(t) * 1e3 for name, t in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dqn", default=None)
    parser.add_argument("--branch", default=None)
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    if args.dqn:
        from abn_torchrl.agents import load_branch, load_dqn_network

        dqn, cfg = load_dqn_network(args.dqn)
        branch = load_branch(args.branch, dqn) if args.branch else AttentionBranch(dqn.feature_channels).eval()
        channels, size = dqn.trunk[0].in_channels, cfg.env.image_size
    else:
        dqn, channels, size = NavQNetwork(3, channels=(16, 32, 32), hidden=128).eval(), 3, 64
        branch = AttentionBranch(dqn.feature_channels).eval()
    scalars = dqn.subgoal_maps.conv.in_channels  # the sub-goal vector's length (5 with the previous action)
    plain, explained = make_q_actor(dqn).eval(), make_explained_policy(dqn, branch)
    variants = {
        "not stacked": ExplainedQNetwork(dqn, branch.fused()),
        "not fused": ExplainedQNetwork(dqn, branch.eval()),
    }
    variants = {name: TensorDictModule(net, in_keys=["image", "subgoal_features"], out_keys=EXPLAINED_OUT_KEYS).eval()
                for name, net in variants.items()}  # fmt: skip
    print(f"policy: {type(explained.module).__name__}")
    rows = []
    with torch.no_grad():
        for batch in (1, 64):
            data = TensorDict({"image": torch.rand(batch, channels, size, size),
                               "subgoal_features": torch.rand(batch, scalars)}, [batch])  # fmt: skip
            policies = {"plain": plain, "explained": explained, **variants}
            rows.append((batch, interleaved_median_ms({name: lambda d=data, m=m: m(d.clone())
                                                       for name, m in policies.items()}, args.repeats)))  # fmt: skip
    print(f"torch threads {args.threads}, input {channels}x{size}x{size}, medians of {args.repeats} calls in turns\n")
    print("| batch | DQN forward [ms] | explained policy (action + map) [ms] | ratio | first convolutions not stacked "
          "[ms] | ratio | branch not fused either [ms] | ratio |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for batch, t in rows:
        cells = [f"{t[name]:.3f} | {t[name] / t['plain']:.2f}" for name in ("explained", "not stacked", "not fused")]
        print(f"| {batch} | {t['plain']:.3f} | " + " | ".join(cells) + " |")

    print("\n| method | 1 map [ms] | ratio to DQN forward | 64 maps [ms] | ratio to DQN forward |")
    print("|---|---:|---:|---:|---:|")
    plain_ms = {batch: t["plain"] for batch, t in rows}
    for name in METHODS:
        method = make_saliency(name, dqn, branch)
        cells = []
        for batch in (1, 64):
            images, subgoals = torch.rand(batch, channels, size, size), torch.rand(batch, scalars)
            repeats = max(3, args.repeats // (20 if name in SLOW else 1))
            t = interleaved_median_ms({name: lambda i=images, s=subgoals, m=method: m(i, s)}, repeats)[name]
            cells += [f"{t:.3f}", f"{t / plain_ms[batch]:.1f}"]
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
