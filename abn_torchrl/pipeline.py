"""``python -m abn_torchrl.pipeline [preset=quick|paper]``: every stage in order, in one run folder.

1. ``tour``: on each layout, plan an RRT* path, drive the scripted sub-goal follower along it and
   write the top-down map (path, sub-goals, trajectory) and a strip of ego views (sim and real).
2. ``dqn``: train a DQN for ``env.input`` (or take ``dqn_checkpoint``) into ``dqn/``; the later
   stages use its best evaluated checkpoint (``best.pt``), as the committed agents do.
3. ``navigation``: evaluate it on held-out episodes in simulation (trajectory plots).
4. ``attention``: distil an attention branch on the frozen DQN into ``attention/`` (branch
   checkpoint, ``distill.json``, ``maps/``: per-action averages, sub-goal sweep, rollout GIFs).
5. ``real proxy``: a quick SegNet (or ``real_proxy.segnet``), the agent in the held-out real look:
   ``navigation.json``, ``navigation.md`` (the paper's Table I, Sim. and Real columns) and, for a
   semantic agent, the Fig. 7 GIFs RGB -> SegNet -> DQN with attention in ``real_demo/``.
6. ``explain``: explanation quality into ``explain/``: deletion / insertion of every saliency
   method with intervals, the sanity check (``explain.json``, ``auc.md``, curves, map grids).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import hydra
import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from abn_torchrl.agents import checked_load, stored_config, training_seeds, validate_real_proxy, view_seeds
from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import load_checkpoint
from abn_torchrl.config import CONF_DIR, ConfigError, require_choices, require_disjoint_seeds, require_positive_int
from abn_torchrl.distill import DistillJob, distill
from abn_torchrl.envs import BASELINES, HomeNavEnv, follow_episode
from abn_torchrl.envs.evaluation import trajectory_poses, trial_record
from abn_torchrl.envs.factory import split_env_config
from abn_torchrl.evaluate import (
    TASK_KEYS,
    evaluate_baseline,
    evaluate_checkpoint,
    write_navigation,
)
from abn_torchrl.explain.quality import ExplainJob, explain
from abn_torchrl.real_demo import DemoJob, real_demo
from abn_torchrl.record import write_run_page
from abn_torchrl.scene import SENSORS, HomeRenderer, available_layouts, get_appearance, save_topdown
from abn_torchrl.scene.ego_views import colorize_depth, colorize_semantic, save_ego_strip
from abn_torchrl.train_dqn import train
from abn_torchrl.train_dqn import validate as validate_training
from abn_torchrl.train_segnet import SegNetJob, data_env_config
from abn_torchrl.train_segnet import run as train_segnet
from abn_torchrl.train_segnet import validate as validate_segnet


def validate(cfg: DictConfig) -> None:
    """Check the whole config before any stage starts (the groups' schemas have run)."""
    require_choices(cfg.tour.layouts, available_layouts(), "tour.layouts")
    require_choices(cfg.evaluate.baselines, BASELINES, "evaluate.baselines")
    require_positive_int(cfg.tour.image_size, "tour.image_size")
    require_positive_int(cfg.tour.frames_in_strip, "tour.frames_in_strip")
    if not cfg.tour.seeds:
        raise ConfigError("tour.seeds must list at least one seed")
    if cfg.dqn_checkpoint is None:
        validate_training(cfg)
        agent, train_cfg = "the agent this run trains", cfg
    else:
        train_cfg = stored_config(checked_load("dqn_checkpoint", load_checkpoint, cfg.dqn_checkpoint, "dqn"))
        agent = "dqn_checkpoint"
    if train_cfg.model.recurrent_hidden:
        raise ConfigError(f"model.recurrent_hidden ({agent}): the pipeline's attention branch explains one-frame "
                          "networks; train and evaluate a recurrent DQN with train_dqn and evaluate")  # fmt: skip
    require_positive_int(cfg.evaluate.trials, "evaluate.trials")
    require_positive_int(cfg.evaluate.real_trials_in_table, "evaluate.real_trials_in_table")
    planned_segnet = None
    if cfg.real_proxy.segnet is None:  # the quick SegNet trained in the run
        validate_segnet(segnet_job(cfg))
        planned_segnet = (split_env_config(data_env_config(segnet_job(cfg)))[0].image_size, view_seeds(cfg.segnet))
    segnet_seeds = validate_real_proxy(cfg.real_proxy, {agent: train_cfg.env}, planned_segnet)
    e = cfg.evaluate
    require_disjoint_seeds(
        "evaluate.seed", range(e.seed, e.seed + e.trials), training_seeds(train_cfg, agent) | segnet_seeds
    )


def task_overrides(cfg: DictConfig) -> dict:
    """The task every row of Table I meets (``evaluate.TASK_KEYS`` of ``env``), whatever the agent trained on."""
    return {key: OmegaConf.to_container(cfg.env, resolve=True)[key] for key in TASK_KEYS}


def segnet_job(cfg: DictConfig) -> SegNetJob:
    """The pipeline's SegNet stage, from its sub-trees."""
    return SegNetJob(cfg.env, cfg.real_proxy, cfg.segnet, cfg.seed, cfg.train.torch_threads)


def real_proxy_stage(cfg: DictConfig, checkpoint: str, branch: str, sim: dict, run_dir: Path) -> None:
    """Train a quick SegNet unless ``real_proxy.segnet`` names one, evaluate the agent in the real
    proxy, write Table I with both columns and, for a semantic agent, the Fig. 7 demo GIFs."""
    proxy = OmegaConf.to_container(cfg.real_proxy, resolve=True)
    if proxy["segnet"] is None:
        proxy["segnet"] = train_segnet(segnet_job(cfg), run_dir / "segnet")["checkpoint"]
    e, homes, task = cfg.evaluate, OmegaConf.to_container(cfg.homes), task_overrides(cfg)
    plots = e.trajectory_plots_per_layout
    real = evaluate_checkpoint(checkpoint, "real", e.trials, e.seed, plots, run_dir, homes, task, real_proxy=proxy)
    baselines = [evaluate_baseline(name, cfg.env, column, e.trials, e.seed, plots, run_dir, homes, proxy)
                 for name in e.baselines for column in ("seen", "real")]  # fmt: skip
    print(write_navigation([sim, real, *baselines], run_dir, e.trials, e.seed, real_trials=e.real_trials_in_table))
    if real["input"] == "semantic":
        demo = DemoJob(checkpoint, branch, proxy, cfg.tour.layouts, e.seed, cfg.maps.gif_max_steps, fps=4,
                       map_variant=cfg.distill.map_variant, torch_threads=cfg.train.torch_threads)  # fmt: skip
        real_demo(demo, run_dir / "real_demo")


def tour(cfg: DictConfig, run_dir: Path) -> dict:
    """Drive the follower on every layout; write maps and ego views; return per-episode stats."""
    env_config, _ = split_env_config(cfg.env)
    options = dataclasses.asdict(env_config) | {"sensors": SENSORS, "image_size": cfg.tour.image_size}
    stats = {}
    jobs = [(name, seed) for name in cfg.tour.layouts for seed in cfg.tour.seeds]
    real = None
    for name, seed in tqdm(jobs, desc="tour: follower episodes", unit="episode"):
        env = HomeNavEnv(**(options | {"layout": (name,)}))
        rollout = follow_episode(env, seed)
        episode = env.episode
        poses = trajectory_poses(rollout)
        save_topdown(
            run_dir / "maps" / f"topdown_{name}_seed{seed}.png",
            env.core.layout_now,
            robot_height=env_config.robot_height,
            start=episode.start,
            goal=episode.goal,
            path=episode.path,
            subgoals=episode.subgoals,
            trajectory=poses[:, :2],
            robot_radius=env_config.robot_radius,
            walks=episode.walks,
        )
        if real is None:
            real = HomeRenderer(env.config.camera, get_appearance("real"))
        picks = np.linspace(0, len(rollout) - 1, cfg.tour.frames_in_strip).round().astype(int)
        homes = env.core.layouts_so_far()  # the walkers where each step found them
        real_views = []
        for i in picks:
            real.load(homes[i])
            real_views.append(real.render(tuple(poses[i]), SENSORS, np.random.default_rng(i)))
        save_ego_strip(
            run_dir / "views" / f"ego_{name}_seed{seed}.png",
            {
                "sim rgb": [rollout["rgb"][i].numpy() for i in picks],
                "sim depth": [colorize_depth(rollout["depth"][i].numpy()) for i in picks],
                "sim semantic": [colorize_semantic(rollout["semantic"][i].numpy()) for i in picks],
                "real rgb": [view["rgb"] for view in real_views],
                "real depth": [colorize_depth(view["depth"]) for view in real_views],
            },
            column_titles=[f"step {i}" for i in picks],
        )
        record = trial_record(env, rollout, seed)
        stats[f"{name}/seed{seed}"] = {key: value for key, value in record.items() if key != "trajectory"}
        env.close()
    write_text_atomic(run_dir / "tour.json", json.dumps(stats, indent=2))
    return stats


def run(cfg: DictConfig, run_dir: Path) -> None:
    """Every stage in order into ``run_dir``."""
    torch.set_num_threads(cfg.train.torch_threads)
    write_text_atomic(run_dir / "config.yaml", OmegaConf.to_yaml(cfg))
    stats = tour(cfg, run_dir)
    ok = sum(s["success"] for s in stats.values())
    print(f"tour: the scripted follower reached the goal in {ok}/{len(stats)} episodes")
    checkpoint = cfg.dqn_checkpoint or train(cfg, run_dir / "dqn")["best_checkpoint"]  # the best evaluated agent
    e = cfg.evaluate
    result = evaluate_checkpoint(str(checkpoint), "seen", e.trials, e.seed, e.trajectory_plots_per_layout, run_dir,
                                 OmegaConf.to_container(cfg.homes), task_overrides(cfg),
                                 reliance=OmegaConf.to_container(e.reliance))  # fmt: skip
    job = DistillJob(str(checkpoint), cfg.distill, cfg.maps, cfg.distill_seed, cfg.train.torch_threads)
    branch = distill(job, run_dir / "attention")
    print(f"attention branch: validation agreement with the DQN {branch['validation']['agreement']:.3f}")
    branch_checkpoint = run_dir / "attention" / "checkpoints" / "attention_branch.pt"
    real_proxy_stage(cfg, str(checkpoint), str(branch_checkpoint), result, run_dir)
    study = ExplainJob({"pipeline": {"dqn": str(checkpoint), "branch": str(branch_checkpoint)}}, cfg.explain,
                       cfg.distill, cfg.maps, cfg.explain_seed, cfg.train.torch_threads)  # fmt: skip
    quality = explain(study, run_dir / "explain")["auc"]["attention"]
    print(
        f"explanation quality: attention deletion AUC {quality['deletion']['dqn_probability']['mean']:.3f}, "
        f"insertion AUC {quality['insertion']['dqn_probability']['mean']:.3f} (DQN probability)"
    )
    print(f"results in {run_dir}; every figure and table: {write_run_page(run_dir)}")


@hydra.main(config_path=str(CONF_DIR), config_name="pipeline", version_base="1.3")
def main(cfg: DictConfig) -> None:
    run_app(cfg, validate, run)


if __name__ == "__main__":
    main()
