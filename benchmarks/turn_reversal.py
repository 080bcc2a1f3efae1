"""Do the stalls end if a greedy agent may not undo its last turn? (a measurement, not a test)

    python benchmarks/turn_reversal.py CHECKPOINT [--columns seen unseen] [--trials 50] [--seed 2000000]
                                       [--out DIR]

8 of v48's 28 held-out stalls turn in place for good, one way and then back (``stall_places.txt``: 6
left-right two-cycles, 2 of two rights and two lefts). The same checkpoint drives the held-out trials of
Table I's columns twice, as ``python -m abn_torchrl.evaluate`` runs them (its own env config with the app's
task): greedy, and greedy with the turn opposite to the last action masked (a left turn right after a right
turn, and the reverse, can only return to the pose before it). Needs ``env.previous_action``. Writes
``turn_reversal.md`` and ``.json``.
"""

from __future__ import annotations

import argparse
import json
import platform
from pathlib import Path

import torch
from omegaconf import OmegaConf
from tensordict.nn import TensorDictModule, TensorDictSequential
from torchrl.data import Categorical
from torchrl.modules import QValueModule

from abn_torchrl.agents import load_dqn
from abn_torchrl.envs.core import TURN_LEFT, TURN_RIGHT
from abn_torchrl.evaluate import column_env, env_overrides, evaluate_policy, evaluation_config

OPPOSITE_TURN = {TURN_LEFT: TURN_RIGHT, TURN_RIGHT: TURN_LEFT}


def no_turn_reversal(actor: torch.nn.Module, n_actions: int = 3) -> TensorDictSequential:
    """``actor``, then torchrl's ``QValueModule`` choosing again among the actions that do not undo its last turn
    (the mask read from ``previous_action``, newest first)."""

    def allowed(previous: torch.Tensor) -> torch.Tensor:
        last = previous[..., :n_actions] > 0
        mask = torch.ones_like(last)
        for turn, opposite in OPPOSITE_TURN.items():
            mask[..., opposite] = ~last[..., turn]
        return mask

    mask = TensorDictModule(allowed, in_keys=["previous_action"], out_keys=["action_mask"])
    return TensorDictSequential(actor, mask, QValueModule(spec=Categorical(n_actions), action_mask_key="action_mask"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint")
    parser.add_argument("--columns", nargs="+", default=["seen", "unseen"], choices=["seen", "unseen"])
    parser.add_argument("--trials", type=int, default=50)
    parser.add_argument("--seed", type=int, help="first episode seed (default: evaluate's)")
    parser.add_argument("--out", type=Path, default=Path("outputs/benchmarks/turn_reversal"))
    args = parser.parse_args()
    torch.set_num_threads(1)
    cfg = evaluation_config()
    seed = cfg.seed if args.seed is None else args.seed
    actor, train_cfg = load_dqn(args.checkpoint)
    if not train_cfg.env.get("previous_action"):
        parser.error(f"{args.checkpoint} was trained without env.previous_action: its last turn is not observed")
    rows = {}
    for rule, policy in (("greedy", actor), ("no turn reversal", no_turn_reversal(actor))):
        for column in args.columns:
            env_cfg = column_env(OmegaConf.merge(train_cfg.env, env_overrides(cfg)), column, cfg.homes, None)
            result = evaluate_policy(rule.replace(" ", "_"), policy, env_cfg, column, args.trials, seed, 0, args.out)
            rows[rule, column] = {k: result[k] for k in ("successes", "trials", "collisions", "clutter_collisions",
                                                         "timeouts", "stalled_timeouts", "spl")}  # fmt: skip
    lines = [f"{args.checkpoint}: greedy, and greedy without undoing the last turn; episodes {seed}-"
             f"{seed + args.trials - 1}, on {platform.node()}.", "",
             "| rule | column | successes | collisions (clutter) | time-outs (stalled) | SPL |",
             "|---|---|---:|---:|---:|---:|"]  # fmt: skip
    for (rule, column), r in rows.items():
        collisions = f"{r['collisions']} ({r['clutter_collisions']})"
        timeouts = f"{r['timeouts']} ({r['stalled_timeouts']})"
        success = f"{r['successes']}/{r['trials']}"
        lines.append(f"| {rule} | {column} | {success} | {collisions} | {timeouts} | {r['spl']:.2f} |")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "turn_reversal.md").write_text("\n".join(lines) + "\n")
    report = {"machine": platform.node(), "checkpoint": args.checkpoint, "first_seed": seed,
              "rows": [{"rule": rule, "column": column, **r} for (rule, column), r in rows.items()]}  # fmt: skip
    (args.out / "turn_reversal.json").write_text(json.dumps(report, indent=1))
    print("\n".join(lines) + f"\n\nwritten to {args.out}")


if __name__ == "__main__":
    main()
