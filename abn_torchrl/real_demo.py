"""``python -m abn_torchrl.real_demo``: the paper's Fig. 7 in the real proxy, one GIF per layout.

The sim-trained semantic DQN drives the robot in the real proxy on the SegNet's output; its
attention branch explains every step. Writes ``real_demo_<layout>.gif`` and ``real_demo.json``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import hydra
import torch
from omegaconf import DictConfig, OmegaConf

from abn_torchrl.agents import (
    checked_load,
    deployed_env,
    load_branch,
    load_one_frame_dqn,
    load_segnet,
    training_seeds,
    validate_real_proxy,
)
from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.config import (
    CONF_DIR,
    ConfigError,
    StageJob,
    require_choices,
    require_disjoint_seeds,
    require_positive_int,
)
from abn_torchrl.envs.evaluation import base_env, rollout_episode, trajectory_poses, trial_record
from abn_torchrl.envs.real_proxy import make_real_proxy_env
from abn_torchrl.explain.figures import episode_overlay, save_rollout_gif
from abn_torchrl.modules import MAP_VARIANTS, make_explained_policy
from abn_torchrl.scene import available_layouts


def validate(cfg: DictConfig) -> None:
    require_positive_int(cfg.max_steps, "max_steps")
    require_positive_int(cfg.fps, "fps")
    require_positive_int(cfg.torch_threads, "torch_threads")
    require_choices(cfg.layouts, available_layouts(), "layouts")
    require_choices([cfg.map_variant], MAP_VARIANTS, "map_variant")
    dqn, train_cfg = checked_load("dqn_checkpoint", load_one_frame_dqn, cfg.dqn_checkpoint)
    if train_cfg.env.input != "semantic":
        raise ConfigError(f"dqn_checkpoint: the demo feeds the SegNet's output to the DQN, so it needs a semantic "
                          f"agent, got input {train_cfg.env.input!r}")  # fmt: skip
    checked_load("attention_checkpoint", load_branch, cfg.attention_checkpoint, dqn)
    segnet_seeds = validate_real_proxy(cfg.real_proxy, {cfg.dqn_checkpoint: train_cfg.env})
    seeds = range(cfg.seed, cfg.seed + len(cfg.layouts))  # layout i runs episode seed + i
    require_disjoint_seeds("seed", seeds, training_seeds(train_cfg, cfg.dqn_checkpoint) | segnet_seeds)


@dataclass
class DemoJob(StageJob):
    """What the demo reads: the semantic DQN and its branch, the real proxy (``env`` keys and ``segnet``), one
    episode per layout from ``seed``, and the GIFs' length, speed and map (the app's config, or the pipeline's)."""

    dqn_checkpoint: str
    attention_checkpoint: str
    real_proxy: Mapping
    layouts: Sequence[str]
    seed: int
    max_steps: int
    fps: int
    map_variant: str
    torch_threads: int = 1


def real_demo(cfg: DemoJob, run_dir: Path) -> dict:
    """One explained rollout per layout in the real proxy; returns each episode's outcome."""
    torch.set_num_threads(cfg.torch_threads)
    dqn, train_cfg = load_one_frame_dqn(cfg.dqn_checkpoint)
    policy = make_explained_policy(dqn, load_branch(cfg.attention_checkpoint, dqn), cfg.map_variant)
    segnet, _ = load_segnet(cfg.real_proxy["segnet"])
    env_cfg = OmegaConf.to_container(OmegaConf.merge(deployed_env(train_cfg), cfg.real_proxy["env"]), resolve=True)
    outcomes = {}
    for i, name in enumerate(cfg.layouts):
        env = make_real_proxy_env(env_cfg | {"layout": [name], "max_steps": cfg.max_steps}, segnet)
        with torch.no_grad():
            rollout = rollout_episode(env, policy, cfg.seed + i)
        nav = base_env(env)
        save_rollout_gif(run_dir / f"real_demo_{name}.gif", nav.core.layouts_so_far(), trajectory_poses(rollout),
                         rollout["image"].numpy(), rollout["attention_map"].numpy(), rollout["action"].numpy(),
                         "semantic", episode_overlay(nav.episode), fps=cfg.fps,
                         camera=rollout["rgb"].numpy())  # fmt: skip
        record = trial_record(env, rollout, cfg.seed + i)
        outcomes[name] = {key: value for key, value in record.items() if key != "trajectory"}
        env.close()
    write_text_atomic(run_dir / "real_demo.json", json.dumps(outcomes, indent=2))
    return outcomes


@hydra.main(config_path=str(CONF_DIR), config_name="real_demo", version_base="1.3")
def main(cfg: DictConfig) -> None:
    outcomes, run_dir = run_app(cfg, validate, lambda cfg, run_dir: real_demo(DemoJob.from_config(cfg), run_dir))
    reached = sum(o["success"] for o in outcomes.values())
    print(f"real-proxy demo: goal reached in {reached}/{len(outcomes)} episodes; GIFs in {run_dir}")


if __name__ == "__main__":
    main()
