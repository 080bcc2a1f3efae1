"""``python -m abn_torchrl.evaluate checkpoint=PATH``: the paper's navigation evaluation, sim and real proxy.

N trials from held-out seeded episodes (random start, given goal), greedy policy; success = final
distance to the goal < 0.5 m. Each checkpoint runs in its own (sim) env and in the real proxy
(``conf/real_proxy``: the held-out look, layout shifts, noisy sensors, SegNet semantics) on the same
episode seeds. Writes ``navigation.json``, ``navigation.md`` (the paper's Table I with its Sim. and
Real columns, one row per checkpoint, plus the all-trials statistics) and top-down trajectory plots.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path

import hydra
import numpy as np
import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, ListConfig, OmegaConf
from tqdm import tqdm

from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import CheckpointError
from abn_torchrl.config import ConfigError, require_choices, require_disjoint_seeds, require_positive_int
from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import base_env, run_trial, summarize
from abn_torchrl.envs.factory import split_env_config
from abn_torchrl.envs.real_proxy import make_real_proxy_env
from abn_torchrl.scene import save_topdown
from abn_torchrl.train_dqn import load_dqn
from abn_torchrl.train_segnet import load_segnet, load_segnet_view_seeds

INPUT_NAMES = {"rgb": "RGB", "depth": "Depth", "semantic": "Semantic Segmentation"}
# what the network was trained to read: an evaluation may not change these
NETWORK_INPUT_KEYS = ("input", "image_size", "semantic_encoding", "max_depth", "subgoal_max_distance")
RUN_CHECKPOINTS = ("dqn", "best")  # the file names train_dqn writes in a run folder
COLUMNS = ("sim", "real")  # the checkpoint's own env; the real proxy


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
    """A short name for a checkpoint: its file stem (``checkpoints/dqn_rgb.pt`` -> ``dqn_rgb``), or the run
    folder's name for a training run's own ``<run>/checkpoints/{dqn,best}.pt`` and for a run folder."""
    path = Path(path)
    if path.is_dir():
        return path.resolve().name
    if path.parent.name == "checkpoints" and path.stem in RUN_CHECKPOINTS:
        return path.resolve().parent.parent.name
    return path.stem


def evaluate_checkpoint(
    path: str,
    trials: int,
    seed: int,
    plots_per_layout: int,
    run_dir: Path,
    overrides: dict | None = None,
    real_proxy: Mapping | None = None,
) -> dict:
    """``trials`` greedy trials of one checkpoint from episode seeds ``seed, seed + 1, ...`` in its own
    env config updated with ``overrides`` or, given ``real_proxy`` (``{"env": {...}, "segnet": PATH}``,
    see ``conf/real_proxy``), in the real proxy; writes trajectory plots; returns metrics and trials."""
    actor, train_cfg = load_dqn(path)
    env_cfg = OmegaConf.merge(train_cfg.env, overrides or {}, real_proxy["env"] if real_proxy else {})
    split_env_config(env_cfg)
    column = "real" if real_proxy else "sim"
    env_dict = OmegaConf.to_container(env_cfg, resolve=True)
    segnet = None
    if real_proxy and env_cfg.input == "semantic":
        segnet, _ = load_segnet(real_proxy["segnet"])
    env = make_real_proxy_env(env_dict, segnet) if real_proxy else make_env(env_dict)
    nav = base_env(env)
    results, plotted = [], {}
    seeds = range(seed, seed + trials)
    with torch.no_grad():
        for episode_seed in tqdm(seeds, desc=f"evaluate {env_cfg.input} ({column})", unit="trial"):
            trial = run_trial(env, actor, episode_seed)
            results.append(trial)
            layout = trial["layout"]
            if plotted.get(layout, 0) < plots_per_layout:
                plotted[layout] = plotted.get(layout, 0) + 1
                episode = nav.episode
                outcome = "success" if trial["success"] else ("collision" if trial["collision"] else "timeout")
                name = f"{agent_name(path)}_{column}_{layout}_seed{episode_seed}_{outcome}.png"
                save_topdown(
                    run_dir / "trajectories" / name,
                    episode.world.layout, robot_height=nav.config.robot_height, start=episode.start,
                    goal=episode.goal, path=episode.path, subgoals=episode.subgoals,
                    trajectory=np.asarray(trial["trajectory"])[:, :2], robot_radius=nav.config.robot_radius,
                )  # fmt: skip
    env.close()
    layouts = sorted({t["layout"] for t in results})
    return {
        "checkpoint": str(path), "agent": agent_name(path), "input": env_cfg.input, "column": column,
        "appearance": env_cfg.appearance, "segnet": str(real_proxy["segnet"]) if segnet is not None else None,
        **summarize(results),
        "per_layout": {name: summarize([t for t in results if t["layout"] == name]) for name in layouts},
        "trials_detail": [{k: v for k, v in t.items() if k != "trajectory"} for t in results],
    }  # fmt: skip


def success_interval(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval (95 % by default) of a success rate: honest at 0 or N successes of few trials."""
    p, n = successes / trials, trials
    centre, half = p + z**2 / (2 * n), z * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    return max(0.0, (centre - half) / (1 + z**2 / n)), min(1.0, (centre + half) / (1 + z**2 / n))


def _cells(result: dict | None, first: int | None) -> dict | None:
    """The summary of ``result``'s trials, or of its first ``first`` trials."""
    if result is None:
        return None
    return summarize(result["trials_detail"][:first]) if first else result


def navigation_table(results: list[dict], real_trials: int | None = None, extra: bool = False) -> str:
    """Markdown shaped like the paper's Table I: per agent, successes, average final distance to
    the goal and collisions, each with a Sim. and a Real (proxy) column. ``real_trials`` counts only
    the first that many real-proxy trials (the paper ran 10 real trials); ``extra`` adds the success
    rate's Wilson 95 % interval, SPL and mean episode length."""
    agents: dict[str, dict] = {}
    for r in results:
        agents.setdefault(r["checkpoint"], {})[r.get("column", "sim")] = r
    metrics = [("# of success trials", lambda s: f"{s['successes']}/{s['trials']}"),
               ("Avg. dist. to goal [m]", lambda s: f"{s['mean_final_distance_m']:.2f}"),
               ("# of collisions", lambda s: str(s["collisions"]))]  # fmt: skip
    if extra:
        metrics += [
            ("success 95 % CI", lambda s: "{:.2f}-{:.2f}".format(*success_interval(s["successes"], s["trials"]))),
            ("SPL", lambda s: f"{s['spl']:.2f}"),
            ("mean steps", lambda s: f"{s['mean_episode_length']:.0f}"),
        ]
    lines = [
        "| Input | agent | " + " | ".join(f"{name} Sim. | {name} Real" for name, _ in metrics) + " |",
        "|---|---|" + "---:|" * (2 * len(metrics)),
    ]
    for columns in agents.values():
        sim, real = columns.get("sim"), _cells(columns.get("real"), real_trials)
        first = next(iter(columns.values()))
        row = [INPUT_NAMES.get(first["input"], first["input"]), first["agent"]]
        for _, cell in metrics:
            row += [cell(sim) if sim else "-", cell(real) if real else "-"]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def write_navigation(results: list[dict], run_dir: Path, trials: int, seed: int, real_trials: int | None = None) -> str:
    """``navigation.json`` (one result, or a list) and ``navigation.md``; returns Table I. With
    ``real_trials``, Table I's Real column counts the first ``real_trials`` real-proxy trials and a
    second table gives every trial of both columns."""
    seeds = f"held-out episode seeds {seed}..{seed + trials - 1}"
    write_text_atomic(run_dir / "navigation.json", json.dumps(results if len(results) > 1 else results[0], indent=2))
    table = navigation_table(results, real_trials)
    real = real_trials is not None and any(r.get("column") == "real" for r in results)
    if real:
        header = (f"Table I: Sim. {trials} trials, Real (proxy) the first {min(real_trials, trials)} trials "
                  f"(as the paper's 10 real runs); {seeds} in both columns (the real proxy's layout shifts change "
                  "the start and goal each seed draws).\n\n")  # fmt: skip
        full = navigation_table(results, extra=True)
        table = header + table + f"\nEvery trial ({trials} per column, for statistics):\n\n" + full
    else:
        table = f"Navigation: {trials} trials per agent, {seeds}.\n\n" + navigation_table(results, extra=True)
    write_text_atomic(run_dir / "navigation.md", table)
    return table


def validate(cfg: DictConfig) -> None:
    """Check every key and checkpoint before any trial runs."""
    require_positive_int(cfg.trials, "trials")
    require_positive_int(cfg.real_trials_in_table, "real_trials_in_table")
    require_positive_int(cfg.torch_threads, "torch_threads")
    if cfg.seed < 0:
        raise ConfigError(f"seed must be non-negative, got {cfg.seed}")
    columns = require_choices(columns_of(cfg), COLUMNS, "columns (or env.appearance)")
    agents = {}
    for path in checkpoints_of(cfg):
        try:
            train_cfg = load_dqn(path)[1]
        except CheckpointError as err:
            raise ConfigError(f"checkpoint: {err}") from None
        agents[path] = OmegaConf.merge(train_cfg.env, env_overrides(cfg))
        split_env_config(agents[path])
        require_disjoint_seeds("seed", range(cfg.seed, cfg.seed + cfg.trials), training_seeds(train_cfg, path))
    if "real" in columns:
        segnet_seeds = validate_real_proxy(cfg.real_proxy, agents)
        require_disjoint_seeds("seed", range(cfg.seed, cfg.seed + cfg.trials), segnet_seeds)


def training_seeds(train_cfg: DictConfig, path: str | Path) -> dict[str, range]:
    """The episode seeds a DQN checkpoint's run trained on and picked its best agent on (its stored config):
    training episodes stay below ``eval_seed`` (``train_dqn.validate``), then come its evaluation episodes."""
    return {f"the training run of {path} (below its eval_seed + train.eval_episodes)":
            range(0, train_cfg.eval_seed + train_cfg.train.eval_episodes)}  # fmt: skip


def validate_real_proxy(real_proxy: DictConfig, agents: Mapping[str, DictConfig],
                        planned_segnet: tuple[int, dict[str, range]] | None = None) -> dict[str, range]:  # fmt: skip
    """The real-proxy checks of every app that runs agents there (evaluate, real_demo, pipeline):
    a held-out appearance, an env config each agent (``{name: its env config}``) runs under, and for the
    semantic agents a SegNet trained on images of their size: the loadable ``real_proxy.segnet``, or
    ``planned_segnet`` (image size, view seeds) for one the caller has yet to train. Returns the episode
    seeds of the SegNet's views (``{what: seeds}``), which the agents' trials must avoid."""
    if real_proxy.env.appearance == "sim":
        raise ConfigError("real_proxy.env.appearance must be a held-out appearance, not 'sim'")
    for env in agents.values():
        split_env_config(OmegaConf.merge(env, real_proxy.env))
    semantic = {name: env for name, env in agents.items() if env.input == "semantic"}
    if not semantic:
        return {}
    if planned_segnet is None:
        try:
            _, size = load_segnet(real_proxy.segnet)
            views = load_segnet_view_seeds(real_proxy.segnet)
        except CheckpointError as err:
            raise ConfigError(f"real_proxy.segnet: {err}") from None
        what, trained = "real_proxy.segnet", "was trained"
    else:
        (size, views), what, trained = planned_segnet, "the run's SegNet", "will train"
    for name, env in semantic.items():
        if env.image_size != size:
            raise ConfigError(f"{what} {trained} on {size} px images; {name} reads {env.image_size} px")
    return {f"the views of {what} ({key})": seeds for key, seeds in views.items()}


def checkpoints_of(cfg: DictConfig) -> list[str]:
    return [str(p) for p in cfg.checkpoint] if isinstance(cfg.checkpoint, ListConfig) else [str(cfg.checkpoint)]


def columns_of(cfg: DictConfig) -> list[str]:
    """``columns``, or the one column ``env.appearance=sim|real`` names on the command line."""
    appearance = env_overrides(cfg).get("appearance")
    return [appearance] if appearance else list(cfg.columns)


def run(cfg: DictConfig, run_dir: Path) -> str:
    torch.set_num_threads(cfg.torch_threads)
    overrides = {k: v for k, v in env_overrides(cfg).items() if k != "appearance"}
    real_proxy = OmegaConf.to_container(cfg.real_proxy, resolve=True)
    results = [
        evaluate_checkpoint(
            path,
            cfg.trials,
            cfg.seed,
            cfg.trajectory_plots_per_layout,
            run_dir,
            overrides,
            real_proxy if column == "real" else None,
        )  # fmt: skip
        for path in checkpoints_of(cfg)
        for column in columns_of(cfg)
    ]
    return write_navigation(results, run_dir, cfg.trials, cfg.seed, cfg.real_trials_in_table)


@hydra.main(config_path="../conf", config_name="evaluate", version_base="1.3")
def main(cfg: DictConfig) -> None:
    table, run_dir = run_app(cfg, validate, run)
    print(table + f"\nresults in {run_dir}")


if __name__ == "__main__":
    main()
