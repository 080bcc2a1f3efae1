"""How close the agents pass the unmapped clutter (a measurement, not a test).

    python benchmarks/passing_margin.py [NAME=]CHECKPOINT... [--baselines oracle] [--episodes 50]
                                        [--seed 2000000] [--near 0.5] [--out DIR]

Every agent drives the held-out episodes of Table I's seen column once, as ``python -m abn_torchrl.evaluate``
runs them (each checkpoint in its own env config with the evaluate app's task; the scripted baselines
blind). Per trial, the gap: the distance from the robot's disc to the nearest clutter item at each pose of its
trajectory. A trial *passes* clutter if it comes within ``--near`` metres of an item; for those that pass and
do not hit it, the smallest gap is the passing margin. Writes ``passing_margin.md`` and ``.json`` to ``--out``
with, per agent, the margins' median and quartiles and the share of passes closer than 5 and 10 cm, next to
its clutter collisions.
"""

from __future__ import annotations

import argparse
import json
import platform
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf
from torchrl.envs.utils import ExplorationType, set_exploration_type
from tqdm import tqdm

from abn_torchrl.agents import load_dqn
from abn_torchrl.envs import baseline_policy, make_env
from abn_torchrl.envs.evaluation import base_env, run_trial
from abn_torchrl.evaluate import agent_name, column_env, env_overrides, evaluation_config

CLOSE_M = (0.05, 0.10)


def evaluate_config(first: int | None, episodes: int) -> tuple[object, range]:
    """The evaluate app's config (no checkpoints) and ``episodes`` held-out seeds from ``first`` (default: the
    app's); torch on one thread, as evaluate runs (``torch_threads``)."""
    torch.set_num_threads(1)
    cfg = evaluation_config()
    start = first if first is not None else cfg.seed
    return cfg, range(start, start + episodes)


def agent_env(cfg, checkpoint: str | None) -> tuple[object, object]:
    """The seen column's env and the policy of a checkpoint (or, for ``None``, the env a baseline drives)."""
    overrides = env_overrides(cfg)
    if checkpoint is None:
        env_cfg = OmegaConf.merge(cfg.env, overrides, {"input": "blind", "extra_sensors": []})
        return column_env(env_cfg, "seen", cfg.homes, None), None
    actor, train_cfg = load_dqn(checkpoint)
    return column_env(OmegaConf.merge(train_cfg.env, overrides), "seen", cfg.homes, None), actor


def margins(env_cfg, policy, seeds: range, desc: str) -> list[dict]:
    """One trial per seed: its outcome and the gap to the nearest clutter item along its trajectory."""
    env = make_env(OmegaConf.to_container(env_cfg, resolve=True))
    nav = base_env(env)
    policy = baseline_policy(policy, env) if isinstance(policy, str) else policy
    trials = []
    with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
        for seed in tqdm(seeds, desc=desc, unit="trial"):
            trial = run_trial(env, policy, seed)
            points = np.asarray(trial["trajectory"])[:, :2]
            gaps = nav.episode.world.clutter_clearance(points) - nav.config.robot_radius
            trials.append({"seed": seed, "success": trial["success"], "collision": trial["collision"],
                           "clutter_collision": trial["clutter_collision"],
                           "smallest_gap_m": float(gaps.min())})  # fmt: skip
    env.close()
    return trials


def summary(trials: list[dict], near: float) -> dict:
    passes = [t["smallest_gap_m"] for t in trials if t["smallest_gap_m"] < near and not t["clutter_collision"]]
    quartiles = np.percentile(passes, [25, 50, 75]).tolist() if passes else [float("nan")] * 3
    return {"trials": len(trials), "successes": sum(t["success"] for t in trials),
            "clutter_collisions": sum(t["clutter_collision"] for t in trials), "passes": len(passes),
            "margin_quartiles_m": quartiles,
            "closer_than": {f"{m:.2f}": float(np.mean([g < m for g in passes])) if passes else float("nan")
                            for m in CLOSE_M}}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoints", nargs="*", help="[NAME=]PATH of dqn checkpoints")
    parser.add_argument("--baselines", nargs="*", default=["oracle"], help="scripted rows (evaluate's baselines)")
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, help="first episode seed (default: evaluate's)")
    parser.add_argument("--near", type=float, default=0.5, help="a trial passes clutter within this many metres")
    parser.add_argument("--out", type=Path, default=Path("outputs/benchmarks/passing_margin"))
    args = parser.parse_args()
    cfg, seeds = evaluate_config(args.seed, args.episodes)
    agents = [(spec.split("=", 1) if "=" in spec else (agent_name(spec), spec)) for spec in args.checkpoints]
    agents += [(name, None) for name in args.baselines]
    results = {}
    for name, checkpoint in agents:
        env_cfg, actor = agent_env(cfg, checkpoint)
        trials = margins(env_cfg, actor if checkpoint else name, seeds, name)
        results[name] = {"checkpoint": checkpoint, **summary(trials, args.near), "trials_detail": trials}
    lines = [f"Passing margin: the smallest gap between the robot's disc and the nearest clutter item in each "
             f"trial that comes within {args.near} m of one and does not hit it; seen homes, episodes "
             f"{seeds.start}-{seeds.stop - 1}, on {platform.node()}.", "",
             "| agent | successes | clutter collisions | passes | margin: 25 % / median / 75 % [m] | "
             "passes < 5 cm | passes < 10 cm |", "|---|---:|---:|---:|---|---:|---:|"]  # fmt: skip
    for name, r in results.items():
        q = " / ".join(f"{v:.3f}" for v in r["margin_quartiles_m"])
        lines.append(f"| {name} | {r['successes']}/{r['trials']} | {r['clutter_collisions']} | {r['passes']} | {q} | "
                     f"{r['closer_than']['0.05']:.2f} | {r['closer_than']['0.10']:.2f} |")  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "passing_margin.md").write_text("\n".join(lines) + "\n")
    (args.out / "passing_margin.json").write_text(json.dumps({"machine": platform.node(), "near_m": args.near,
                                                              "agents": results}, indent=1))  # fmt: skip
    print("\n".join(lines) + f"\n\nwritten to {args.out}")


if __name__ == "__main__":
    main()
