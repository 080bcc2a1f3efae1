"""``python -m abn_torchrl.evaluate checkpoint=PATH``: the paper's navigation evaluation, with blind baselines.

N trials from held-out seeded episodes (random start, given goal, unmapped clutter), greedy policy;
success = final distance to the goal < 0.5 m. Each checkpoint runs in its own env config in three
columns on the same episode seeds: the seen homes and the unseen homes (``conf/homes``) in the sim
look, and the real proxy (``conf/real_proxy``: the held-out look, layout shifts, noisy sensors, SegNet
semantics) in the seen homes. Rows without a camera (``baselines``: the scripted sub-goal follower,
and the oracle that plans on the true map as an upper bound; a blind DQN is a checkpoint with
``env.input=blind``) measure what the camera adds, and each
checkpoint's camera reliance is measured on its seen trials. Writes ``navigation.json``,
``navigation.md`` (Table I plus the all-trials statistics, the mean over the checkpoints that are seeds of one
recipe, and the reliance table),
``camera_reliance.png`` and top-down trajectory plots.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import hydra
import numpy as np
import torch
from omegaconf import DictConfig, ListConfig, OmegaConf
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.modules import EGreedyModule
from tqdm import tqdm

from abn_torchrl.agents import (
    checked_load,
    load_dqn,
    load_dqn_ensemble,
    load_segnet,
    recipe_id,
    training_seeds,
    validate_real_proxy,
)
from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.config import (
    CONF_DIR,
    ConfigError,
    compose_app,
    require_choices,
    require_disjoint_seeds,
    require_number,
    require_positive_int,
)
from abn_torchrl.envs import BASELINE_INPUTS, BASELINES, baseline_policy, make_env
from abn_torchrl.envs.counterfactual import CameraReliance
from abn_torchrl.envs.evaluation import base_env, run_trial, success_interval, summarize
from abn_torchrl.envs.factory import split_env_config
from abn_torchrl.envs.real_proxy import make_real_proxy_env
from abn_torchrl.modules import carry_recurrent_state
from abn_torchrl.record import save_reliance_figure
from abn_torchrl.scene import save_topdown
from abn_torchrl.scene.layout import resolve_scene_path

INPUT_NAMES = {"rgb": "RGB", "depth": "Depth", "semantic": "Semantic Segmentation", "blind": "Blind (no camera)",
               "entity_ids": "Entity ids (perfect detector)",
               "points": "3-D points, noise-free (no detector)"}  # fmt: skip
# what the network was trained to read: an evaluation may not change these
NETWORK_INPUT_KEYS = ("input", "image_size", "semantic_encoding", "max_depth", "subgoal_max_distance")
RUN_CHECKPOINTS = ("dqn", "best")  # the file names train_dqn writes in a run folder
COLUMNS = ("seen", "unseen", "real")  # sim look in the seen / unseen homes; the real proxy in the seen homes
COLUMN_TITLES = {"seen": "Seen", "unseen": "Unseen", "real": "Real"}
# the task every row is evaluated on, from this app's env config, whatever the agent trained on
TASK_KEYS = ("clutter", "subgoal_track_radius", "collision_margin", "replay_failed")


def env_overrides(cfg: DictConfig) -> dict:
    """The ``env`` keys to apply over a checkpoint's env config: the task (``TASK_KEYS`` of this app's
    ``env``, so every row meets the same clutter), then ``env_overrides``. Keys that change what the
    network reads, and the look (the columns pick it), are refused."""
    extra = OmegaConf.to_container(cfg.env_overrides, resolve=True) if cfg.env_overrides else {}
    fixed = sorted(set(extra) & {*NETWORK_INPUT_KEYS, "appearance"})
    if fixed:
        why = (
            "the columns pick the look" if fixed[0] == "appearance" else "the checkpoint's network was trained with it"
        )
        raise ConfigError(f"env_overrides.{fixed[0]} cannot be overridden: {why}")  # fmt: skip
    env = OmegaConf.to_container(cfg.env, resolve=True)
    return {key: env[key] for key in TASK_KEYS} | extra


def evaluation_config(overrides: Sequence[str] = ()) -> DictConfig:
    """This app's config without checkpoints, composed outside a Hydra run (for benchmarks and scripts
    that drive its columns), with ``overrides`` in Hydra's syntax."""
    return compose_app("evaluate", ["checkpoint=[]", *overrides])


def agent_name(path: str | Path) -> str:
    """A short name for a checkpoint: its file stem (``checkpoints/dqn_rgb.pt`` -> ``dqn_rgb``), or for a
    training run's own checkpoints the run folder's name: ``<run>`` for the last one (``dqn.pt``, and the
    run folder itself), ``<run>_best`` for ``best.pt``, so both fit in one table."""
    path = Path(path)
    if path.is_dir():
        return path.resolve().name
    if path.parent.name == "checkpoints" and path.stem in RUN_CHECKPOINTS:
        run = path.resolve().parent.parent.name
        return f"{run}_best" if path.stem == "best" else run
    return path.stem


def column_env(env: Mapping | DictConfig, column: str, homes: Mapping, real_proxy_env: Mapping | None) -> DictConfig:
    """An agent's env config for a Table I column: the seen or unseen homes, and for ``real`` the
    real proxy's keys (``real_proxy_env``) in the seen homes."""
    layout = list(homes["unseen" if column == "unseen" else "seen"])
    return OmegaConf.merge(env, {"layout": layout}, real_proxy_env if column == "real" else {})


def epsilon_greedy(policy: Callable, action_spec, epsilon: float) -> Callable:
    """``policy`` with its action replaced by a random one with probability ``epsilon`` (torch's generator)."""
    explore = EGreedyModule(action_spec, eps_init=epsilon, eps_end=epsilon)
    return lambda tensordict: explore(policy(tensordict))


def evaluate_policy(
    agent: str,
    policy: Callable | str,
    env_cfg: DictConfig,
    column: str,
    trials: int,
    seed: int,
    plots_per_layout: int,
    run_dir: Path,
    segnet_path: str | None = None,
    reliance: Mapping | None = None,
    epsilon: float = 0.0,
) -> dict:
    """``trials`` episodes of ``policy`` (a name of ``BASELINES``: that scripted row) from episode seeds
    ``seed, seed + 1, ...`` in ``env_cfg`` (a real-proxy config for ``column="real"``); writes
    trajectory plots; returns metrics and trials. Given ``reliance`` (``max_distance_m``,
    ``min_pixels``), also measures the policy's camera reliance (:class:`CameraReliance`). With
    ``epsilon`` > 0 a random action replaces the greedy one with that probability (drawn from torch's
    generator seeded by the episode seed, so a trial repeats); camera reliance stays on the greedy actions."""
    env_dict = OmegaConf.to_container(env_cfg, resolve=True)
    segnet = load_segnet(segnet_path)[0] if segnet_path and env_cfg.input == "semantic" else None
    env = make_real_proxy_env(env_dict, segnet) if column == "real" else make_env(env_dict)
    nav = base_env(env)
    if isinstance(policy, str):
        policy = baseline_policy(policy, env)
    else:  # a recurrent DQN's env carries its hidden state
        env = carry_recurrent_state(env, policy)
    probe = CameraReliance(policy, env, **reliance) if reliance else None
    acting = epsilon_greedy(probe or policy, env.action_spec, epsilon) if epsilon else probe or policy
    results, plotted = [], {}
    with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
        for episode_seed in tqdm(range(seed, seed + trials), desc=f"evaluate {agent} ({column})", unit="trial"):
            if epsilon:
                torch.manual_seed(episode_seed)
            trial = run_trial(env, acting, episode_seed)
            results.append(trial)
            layout = trial["layout"]
            if plotted.get(layout, 0) < plots_per_layout:
                plotted[layout] = plotted.get(layout, 0) + 1
                episode = nav.episode
                outcome = "success" if trial["success"] else ("collision" if trial["collision"] else "timeout")
                save_topdown(
                    run_dir / "trajectories" / f"{agent}_{column}_{layout}_seed{episode_seed}_{outcome}.png",
                    nav.core.layout_now, robot_height=nav.config.robot_height, start=episode.start,
                    goal=episode.goal, path=episode.path, subgoals=episode.subgoals,
                    trajectory=np.asarray(trial["trajectory"])[:, :2], robot_radius=nav.config.robot_radius,
                    walks=episode.walks,
                )  # fmt: skip
    env.close()
    layouts = sorted({t["layout"] for t in results})
    result = {
        "agent": agent, "input": env_cfg.input, "column": column, "appearance": env_cfg.appearance, "epsilon": epsilon,
        "layouts": list(env_cfg.layout), "segnet": str(segnet_path) if segnet is not None else None,
        "walkers": env_dict.get("clutter", {}).get("walkers", 0),  # the task: persons walking across the path
        **summarize(results),
        "per_layout": {name: summarize([t for t in results if t["layout"] == name]) for name in layouts},
        "trials_detail": [{k: v for k, v in t.items() if k != "trajectory"} for t in results],
    }  # fmt: skip
    if probe is not None:
        changed = sum(probe.records)
        result["camera_reliance"] = {"states": len(probe.records), "changed": changed, "share": probe.reliance,
                                     "max_distance_m": probe.max_distance}  # fmt: skip
    return result


def evaluate_checkpoint(
    path: str | Sequence[str],
    column: str,
    trials: int,
    seed: int,
    plots_per_layout: int,
    run_dir: Path,
    homes: Mapping,
    overrides: Mapping | None = None,
    real_proxy: Mapping | None = None,
    reliance: Mapping | None = None,
    epsilon: float = 0.0,
    name: str | None = None,
) -> dict:
    """One checkpoint in one column: its own env config updated with ``overrides`` in the column's
    homes (``homes``: seen and unseen layout names); ``real`` needs ``real_proxy`` (``{"env": {...},
    "segnet": PATH}``, see ``conf/real_proxy``). ``reliance`` and ``epsilon`` as for :func:`evaluate_policy`;
    an epsilon-greedy agent's name ends in ``_eps<epsilon>``. A list of paths is one agent, the ensemble of
    their Q-values (:func:`~abn_torchrl.agents.load_dqn_ensemble`), in the first one's env config; ``name`` names
    the row (default: the checkpoint's run)."""
    ensemble = not isinstance(path, str | Path)
    if ensemble:
        actor, configs = load_dqn_ensemble(path)
        train_cfg = configs[0]
    else:
        actor, train_cfg = load_dqn(path)
    proxy_env = real_proxy["env"] if real_proxy else None
    env_cfg = column_env(OmegaConf.merge(train_cfg.env, overrides or {}), column, homes, proxy_env)
    segnet = real_proxy["segnet"] if column == "real" else None
    name = (name or agent_name(path)) + (f"_eps{epsilon:g}" if epsilon else "")
    result = evaluate_policy(name, actor, env_cfg, column, trials, seed, plots_per_layout, run_dir, segnet, reliance,
                             epsilon)  # fmt: skip
    members = ({"ensemble": [str(member) for member in path]} if ensemble
               else {"recipe": recipe_id(train_cfg), "train_seed": train_cfg.seed})  # fmt: skip
    return {"checkpoint": " + ".join(map(str, path)) if ensemble else str(path), **members, **result}


def evaluate_baseline(
    name: str, env: Mapping, column: str, trials: int, seed: int, plots_per_layout: int, run_dir: Path,
    homes: Mapping, real_proxy: Mapping | None = None,
) -> dict:  # fmt: skip
    """A scripted row without a checkpoint in ``env`` with the column's homes (no sensor is rendered):
    ``follower``, the sub-goal follower (the paper's map alone, blind); ``oracle``, which plans on the true
    map, clutter included (a privileged upper bound for the action set); ``replanner`` and ``geodesic``,
    which know the map plus the clutter items seen in the camera's entity ids (a classical navigation stack
    with a perfect detector: RRT* again at each sighting, or the shortest way from any pose); ``occupancy``,
    which knows the map plus the cells its camera's 3-D points hit (RRT* again when the path ahead is
    blocked; no detector)."""
    blind = OmegaConf.merge(env, {"input": "blind", "extra_sensors": []})
    env_cfg = column_env(blind, column, homes, real_proxy["env"] if real_proxy else None)
    result = evaluate_policy(name, name, env_cfg, column, trials, seed, plots_per_layout, run_dir)
    return {"checkpoint": None, **result, "input": BASELINE_INPUTS[name]}


def _cells(result: dict | None, first: int | None) -> dict | None:
    """The summary of ``result``'s trials, or of its first ``first`` trials (summarised again, so that results
    written before a metric existed get it wherever their trial records hold what it needs)."""
    if result is None:
        return None
    return summarize(result["trials_detail"][:first])


def _timeouts(summary: dict) -> str:
    stalled = summary.get("stalled_timeouts")
    return f"{summary['timeouts']} ({'-' if stalled is None else stalled})"


def navigation_table(results: list[dict], real_trials: int | None = None, extra: bool = False) -> str:
    """Markdown shaped like the paper's Table I: per agent (and baseline), successes, average final
    distance to the goal and collisions (with unmapped clutter in brackets), each in a Seen, Unseen
    and Real (proxy) column as far as evaluated. ``real_trials`` counts only the first that many
    real-proxy trials (the paper ran 10 real trials); ``extra`` adds the success rate's Wilson 95 %
    interval, the time-outs (those that stalled in brackets), SPL and mean episode length."""
    rows: dict[str, dict] = {}
    for r in results:
        rows.setdefault(r["checkpoint"] or r["agent"], {})[r["column"]] = r
    columns = [c for c in COLUMNS if any(c in row for row in rows.values())]
    metrics = [("# of success trials", lambda s: f"{s['successes']}/{s['trials']}"),
               ("Avg. dist. to goal [m]", lambda s: f"{s['mean_final_distance_m']:.2f}"),
               ("# of collisions (clutter)", lambda s: f"{s['collisions']} ({s['clutter_collisions']})")]  # fmt: skip
    if extra:
        metrics += [
            ("success 95 % CI", lambda s: "{:.2f}-{:.2f}".format(*success_interval(s["successes"], s["trials"]))),
            ("# of time-outs (stalled)", _timeouts),
            ("SPL", lambda s: f"{s['spl']:.2f}"),
            ("mean steps", lambda s: f"{s['mean_episode_length']:.0f}"),
        ]
    header = [f"{name} {COLUMN_TITLES[column]}" for name, _ in metrics for column in columns]
    lines = ["| Input | agent | " + " | ".join(header) + " |", "|---|---|" + "---:|" * len(header)]
    for row in rows.values():
        cells = {column: _cells(row.get(column), real_trials if column == "real" else None) for column in columns}
        first = next(iter(row.values()))
        line = [INPUT_NAMES.get(first["input"], first["input"]), first["agent"]]
        line += [cell(cells[column]) if cells[column] else "-" for _, cell in metrics for column in columns]
        lines.append("| " + " | ".join(line) + " |")
    return "\n".join(lines) + "\n"


def seeds_table(results: list[dict]) -> str:
    """Markdown: a row per recipe that several of the checkpoints share with different seeds (the same ``recipe``
    id: trained under one config but for the seed), with per column the mean success count over those seeds and
    its range, and the mean collisions and SPL; a column that not every seed ran in is left out of the row. A
    recipe two of whose checkpoints share a seed (one run's ``best.pt`` and last weights) gets no row. Empty
    without such a recipe."""
    by_recipe: dict[str, list[dict]] = {}
    for r in results:
        if "recipe" in r:
            by_recipe.setdefault(r["recipe"], []).append(r)
    recipes = []  # per recipe: its checkpoints' seeds and rows
    for rows in by_recipe.values():
        seeds = {r["checkpoint"]: r["train_seed"] for r in rows}
        if len(seeds) > 1 and len(set(seeds.values())) == len(seeds):
            recipes.append((seeds, rows))
    if not recipes:
        return ""
    columns = [c for c in COLUMNS if any(r["column"] == c for _, rows in recipes for r in rows)]

    def successes(column_rows: list[dict]) -> str:
        counts = [r["successes"] for r in column_rows]
        return f"{np.mean(counts):.1f}/{column_rows[0]['trials']} ({min(counts)}-{max(counts)})"

    metrics = [("success, mean (range)", successes),
               ("collisions", lambda rows: f"{np.mean([r['collisions'] for r in rows]):.1f}"),
               ("SPL", lambda rows: f"{np.mean([r['spl'] for r in rows]):.2f}")]  # fmt: skip
    header = [f"{name} {COLUMN_TITLES[column]}" for name, _ in metrics for column in columns]
    lines = ["| Input | seeds | agents | " + " | ".join(header) + " |", "|---|---:|---|" + "---:|" * len(header)]
    for seeds, rows in recipes:
        agents = {r["checkpoint"]: r["agent"] for r in rows}
        by_column = {column: [r for r in rows if r["column"] == column] for column in columns}
        line = [INPUT_NAMES.get(rows[0]["input"], rows[0]["input"]), str(len(seeds)), ", ".join(agents.values())]
        line += [cell(by_column[c]) if len(by_column[c]) == len(seeds) else "-" for _, cell in metrics for c in columns]
        lines.append("| " + " | ".join(line) + " |")
    return "\n".join(lines) + "\n"


def reliance_table(results: list[dict]) -> str:
    """Markdown: per agent, the camera reliance measured on its seen-column trials."""
    lines = ["| agent | input | states with clutter in view | action changes without it | camera reliance (95 % CI) |",
             "|---|---|---:|---:|---:|"]  # fmt: skip
    for r in results:
        if "camera_reliance" in r:
            c = r["camera_reliance"]
            ci = "{:.2f}-{:.2f}".format(*success_interval(c["changed"], c["states"])) if c["states"] else "-"
            share = f"{c['share']:.2f}" if c["states"] else "-"
            lines.append(f"| {r['agent']} | {r['input']} | {c['states']} | {c['changed']} | {share} ({ci}) |")
    return "\n".join(lines) + "\n"


def write_navigation(results: list[dict], run_dir: Path, trials: int, seed: int, real_trials: int | None = None) -> str:
    """``navigation.json`` (one result, or a list), ``navigation.md`` and, where measured, the camera
    reliance figure; returns Table I. With ``real_trials``, Table I's Real column counts the first
    ``real_trials`` real-proxy trials and a second table gives every trial of every column."""
    seeds = f"held-out episode seeds {seed}..{seed + trials - 1}"
    write_text_atomic(run_dir / "navigation.json", json.dumps(results if len(results) > 1 else results[0], indent=2))
    table = navigation_table(results, real_trials)
    layouts: dict[str, list[str]] = {}
    for r in results:
        layouts.setdefault(r["column"], r["layouts"])
    homes = "; ".join(f"{COLUMN_TITLES[column]}: {', '.join(names)}" for column, names in layouts.items())
    if real_trials is not None and any(r["column"] == "real" for r in results):
        header = (f"Table I: {trials} trials per column, Real (proxy) the first {min(real_trials, trials)} "
                  f"(as the paper's 10 real runs); {seeds} in every column (the real proxy's layout shifts change "
                  f"the start and goal each seed draws). Homes: {homes}.\n\n")  # fmt: skip
        table = header + table + f"\nEvery trial ({trials} per column, for statistics):\n\n"
        table += navigation_table(results, extra=True)
    else:
        table = f"Navigation: {trials} trials per agent and column, {seeds}. Homes: {homes}.\n\n"
        table += navigation_table(results, extra=True)
    seeds_rows = seeds_table(results)
    if seeds_rows:
        table += (f"\nAcross training seeds: the checkpoints trained under one config but for the seed, over all "
                  f"{trials} trials of each column.\n\n" + seeds_rows)  # fmt: skip
    if any("camera_reliance" in r for r in results):
        measured = [r for r in results if "camera_reliance" in r]
        table += ("\nCamera reliance (seen homes): of the states with unmapped clutter in view nearer than "
                  f"{measured[0]['camera_reliance']['max_distance_m']} m, the share whose greedy action changes "
                  "when the same pose is rendered without the clutter.\n\n" + reliance_table(results))  # fmt: skip
        save_reliance_figure(measured, run_dir / "camera_reliance.png")
    write_text_atomic(run_dir / "navigation.md", table)
    return table


def validate(cfg: DictConfig) -> None:
    """Check every key and checkpoint before any trial runs."""
    require_positive_int(cfg.trials, "trials")
    require_positive_int(cfg.real_trials_in_table, "real_trials_in_table")
    require_positive_int(cfg.torch_threads, "torch_threads")
    if not 0 <= require_number(cfg.epsilon, "epsilon") < 1:
        raise ConfigError(f"epsilon must be in [0, 1), got {cfg.epsilon!r}")
    if isinstance(cfg.seed, bool) or not isinstance(cfg.seed, int) or cfg.seed < 0:
        raise ConfigError(f"seed must be a non-negative integer, got {cfg.seed!r}")
    columns = require_choices(cfg.columns, COLUMNS, "columns")
    if cfg.baselines:
        require_choices(cfg.baselines, BASELINES, "baselines")
    for key in ("max_distance_m", "min_pixels"):
        if not require_number(cfg.reliance[key], f"reliance.{key}") > 0:
            raise ConfigError(f"reliance.{key} must be positive, got {cfg.reliance[key]!r}")
    agents = {}
    for path in checkpoints_of(cfg):
        agents[path] = check_agent(cfg, checked_load("checkpoint", load_dqn, path)[1], path, columns)
    for name, members in (cfg.ensembles or {}).items():
        key = f"ensembles.{name}"
        if not isinstance(members, ListConfig) or len(members) < 2:
            raise ConfigError(f"{key} must be a list of at least two dqn checkpoints, got {members!r}")
        paths = [str(member) for member in members]
        for path, train_cfg in zip(paths, checked_load(key, load_dqn_ensemble, paths)[1], strict=True):
            agents[path] = check_agent(cfg, train_cfg, path, columns)
    if "real" in columns:
        segnet_seeds = validate_real_proxy(cfg.real_proxy, agents)
        require_disjoint_seeds("seed", range(cfg.seed, cfg.seed + cfg.trials), segnet_seeds)


def check_agent(cfg: DictConfig, train_cfg: DictConfig, path: str, columns: list[str]) -> DictConfig:
    """The env config a checkpoint is evaluated in, checked in every column: its homes and seeds held out."""
    env = OmegaConf.merge(train_cfg.env, env_overrides(cfg))
    for column in columns:
        split_env_config(column_env(env, column, cfg.homes, cfg.real_proxy.env))
    if "unseen" in columns:
        require_unseen(train_cfg.env.layout, cfg.homes.unseen, path)
    require_disjoint_seeds("seed", range(cfg.seed, cfg.seed + cfg.trials), training_seeds(train_cfg, path))
    return env


def require_unseen(trained: list[str], unseen: list[str], path: str | Path) -> None:
    """The unseen homes must be homes the agent never trained in (its training ``env.layout``)."""
    trained_files = {resolve_scene_path(name).resolve() for name in trained}
    shared = [name for name in unseen if resolve_scene_path(name).resolve() in trained_files]
    if shared:
        raise ConfigError(f"homes.unseen: {path} was trained in {shared}; the unseen split must hold homes no "
                          f"training run used (its env.layout: {list(trained)})")  # fmt: skip


def checkpoints_of(cfg: DictConfig) -> list[str]:
    return [str(p) for p in cfg.checkpoint] if isinstance(cfg.checkpoint, ListConfig) else [str(cfg.checkpoint)]


def run(cfg: DictConfig, run_dir: Path) -> str:
    torch.set_num_threads(cfg.torch_threads)
    overrides = env_overrides(cfg)
    real_proxy = OmegaConf.to_container(cfg.real_proxy, resolve=True)
    homes = OmegaConf.to_container(cfg.homes, resolve=True)
    reliance = OmegaConf.to_container(cfg.reliance, resolve=True)
    plots = cfg.trajectory_plots_per_layout
    agents = [(path, None) for path in checkpoints_of(cfg)]
    agents += [([str(m) for m in members], name) for name, members in (cfg.ensembles or {}).items()]
    results = []
    for column in cfg.columns:
        for path, name in agents:
            results.append(evaluate_checkpoint(path, column, cfg.trials, cfg.seed, plots, run_dir, homes, overrides,
                                               real_proxy, reliance if column == "seen" else None, cfg.epsilon,
                                               name))  # fmt: skip
        for name in cfg.baselines or []:
            results.append(evaluate_baseline(name, OmegaConf.merge(cfg.env, overrides), column, cfg.trials,
                                             cfg.seed, plots, run_dir, homes, real_proxy))  # fmt: skip
    return write_navigation(results, run_dir, cfg.trials, cfg.seed, cfg.real_trials_in_table)


@hydra.main(config_path=str(CONF_DIR), config_name="evaluate", version_base="1.3")
def main(cfg: DictConfig) -> None:
    table, run_dir = run_app(cfg, validate, run)
    print(table + f"\nresults in {run_dir}")


if __name__ == "__main__":
    main()
