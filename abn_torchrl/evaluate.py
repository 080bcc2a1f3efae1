"""``python -m abn_torchrl.evaluate checkpoint=PATH``: the paper's navigation evaluation.

N trials from held-out seeded episodes (random start, given goal), greedy policy; success = final
distance to the goal < 0.5 m. Writes ``navigation.json``, ``navigation.md`` (the paper's Table I,
sim or real column, one row per checkpoint) and top-down trajectory plots.
"""

from __future__ import annotations

import json
from pathlib import Path

import hydra
import numpy as np
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, ListConfig, OmegaConf
from tqdm import tqdm

from abn_torchrl.checkpoint import CheckpointError, load_checkpoint
from abn_torchrl.config import ConfigError, require_positive_int
from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import base_env, run_trial, summarize
from abn_torchrl.envs.factory import split_env_config
from abn_torchrl.scene import save_topdown
from abn_torchrl.train_dqn import load_dqn

INPUT_NAMES = {"rgb": "RGB", "depth": "Depth", "semantic": "Semantic Segmentation"}
# what the network was trained to read: an evaluation may not change these
NETWORK_INPUT_KEYS = ("input", "image_size", "semantic_encoding", "max_depth", "subgoal_max_distance")


def env_overrides(cfg: DictConfig) -> dict:
    """The ``env.*`` keys given on the command line, with their composed values, to apply over a
    checkpoint's env config; keys that change what the network reads are refused."""
    keys = []
    for item in HydraConfig.get().overrides.task:
        key = item.lstrip("+").partition("=")[0]
        if key.startswith("env."):
            keys.append(key.removeprefix("env.").split(".")[0])
    fixed = sorted(set(keys) & set(NETWORK_INPUT_KEYS))
    if fixed:
        raise ConfigError(f"env.{fixed[0]} is fixed by the checkpoint the network was trained with; do not override it")
    env = OmegaConf.to_container(cfg.env, resolve=True)
    return {key: env[key] for key in dict.fromkeys(keys)}


def agent_name(path: str | Path) -> str:
    """A short name for a checkpoint: its file stem, or the run folder's name for ``.../checkpoints/*.pt``."""
    path = Path(path)
    if path.is_dir():
        return path.name
    return path.parent.parent.name if path.parent.name == "checkpoints" else path.stem


def evaluate_checkpoint(
    path: str, trials: int, seed: int, plots_per_layout: int, run_dir: Path, overrides: dict | None = None
) -> dict:
    """``trials`` greedy trials of one checkpoint from episode seeds ``seed, seed + 1, ...`` (its own
    env config updated with ``overrides``); writes trajectory plots; returns metrics and trials."""
    actor, train_cfg = load_dqn(path)
    env_cfg = OmegaConf.merge(train_cfg.env, overrides or {})
    split_env_config(env_cfg)
    env = make_env(OmegaConf.to_container(env_cfg, resolve=True))
    nav = base_env(env)
    results, plotted = [], {}
    seeds = range(seed, seed + trials)
    with torch.no_grad():
        for episode_seed in tqdm(seeds, desc=f"evaluate {env_cfg.input} ({env_cfg.appearance})", unit="trial"):
            trial = run_trial(env, actor, episode_seed)
            results.append(trial)
            layout = trial["layout"]
            if plotted.get(layout, 0) < plots_per_layout:
                plotted[layout] = plotted.get(layout, 0) + 1
                episode = nav.episode
                outcome = "success" if trial["success"] else ("collision" if trial["collision"] else "timeout")
                name = f"{agent_name(path)}_{env_cfg.appearance}_{layout}_seed{episode_seed}_{outcome}.png"
                save_topdown(
                    run_dir / "trajectories" / name,
                    episode.world.layout, robot_height=nav.config.robot_height, start=episode.start,
                    goal=episode.goal, path=episode.path, subgoals=episode.subgoals,
                    trajectory=np.asarray(trial["trajectory"])[:, :2], robot_radius=nav.config.robot_radius,
                )  # fmt: skip
    env.close()
    layouts = sorted({t["layout"] for t in results})
    return {
        "checkpoint": str(path), "agent": agent_name(path), "input": env_cfg.input,
        "appearance": env_cfg.appearance, **summarize(results),
        "per_layout": {name: summarize([t for t in results if t["layout"] == name]) for name in layouts},
        "trials_detail": [{k: v for k, v in t.items() if k != "trajectory"} for t in results],
    }  # fmt: skip


def navigation_table(results: list[dict]) -> str:
    """Markdown shaped like the paper's Table I (one appearance column)."""
    appearance = {r["appearance"] for r in results}
    column = "Sim." if appearance == {"sim"} else "Real proxy" if appearance == {"real"} else "/".join(appearance)
    lines = [
        f"| Input | agent | # of success trials ({column}) | Avg. dist. to goal [m] | # of collisions | SPL | "
        "mean steps |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in results:
        lines.append(
            f"| {INPUT_NAMES.get(r['input'], r['input'])} | {r['agent']} | {r['successes']}/{r['trials']} | "
            f"{r['mean_final_distance_m']:.2f} | {r['collisions']} | {r['spl']:.2f} | {r['mean_episode_length']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def write_navigation(results: list[dict], run_dir: Path, trials: int, seed: int) -> str:
    """``navigation.json`` (one result, or a list) and ``navigation.md``; returns the table."""
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "navigation.json").write_text(json.dumps(results if len(results) > 1 else results[0], indent=2))
    table = navigation_table(results)
    header = f"Navigation: {trials} trials per agent, held-out episode seeds {seed}..{seed + trials - 1}.\n\n"
    (run_dir / "navigation.md").write_text(header + table)
    return table


@hydra.main(config_path="../conf", config_name="evaluate", version_base="1.3")
def main(cfg: DictConfig) -> None:
    checkpoints = list(cfg.checkpoint) if isinstance(cfg.checkpoint, ListConfig) else [cfg.checkpoint]
    try:
        require_positive_int(cfg.trials, "trials")
        if cfg.seed < 0:
            raise ConfigError(f"seed must be non-negative, got {cfg.seed}")
        overrides = env_overrides(cfg)
        for path in checkpoints:
            load_checkpoint(path, "dqn")
    except (ConfigError, CheckpointError) as err:
        raise SystemExit(f"error: {err}") from None
    torch.set_num_threads(cfg.torch_threads)
    run_dir = Path(HydraConfig.get().runtime.output_dir)
    results = [
        evaluate_checkpoint(str(path), cfg.trials, cfg.seed, cfg.trajectory_plots_per_layout, run_dir, overrides)
        for path in checkpoints
    ]
    table = write_navigation(results, run_dir, cfg.trials, cfg.seed)
    print(table + f"\nresults in {run_dir}")


if __name__ == "__main__":
    main()
