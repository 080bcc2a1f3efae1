"""``python -m abn_torchrl.distill dqn_checkpoint=PATH``: the attention branch on a frozen DQN.

Collect states by running the DQN (greedy plus a small epsilon) with a torchrl collector -> store
image, sub-goal, Q-values and the DQN's feature map in a torchrl storage -> split by episode -> train
only the branch with AttentionBranchLoss (SGD + momentum, the paper's step schedule) -> write the
branch checkpoint, ``distill.json`` and the map figures under ``maps/``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import hydra
import torch
from omegaconf import DictConfig, OmegaConf
from tensordict import TensorDictBase
from torchrl.record import CSVLogger

from abn_torchrl.agents import deployed_env, load_one_frame_dqn
from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import save_checkpoint
from abn_torchrl.config import CONF_DIR, StageJob, require_positive_int
from abn_torchrl.distillation import (
    collect_dataset,
    split_by_episode,
    sweep_picks,
    train_branch,
    validation_metrics,
)
from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import base_env, rollout_episode, trajectory_poses
from abn_torchrl.explain.figures import (
    episode_overlay,
    save_per_action_average,
    save_rollout_gif,
    save_subgoal_sweep,
)
from abn_torchrl.explain.paper_figures import SWEEP_ANGLES, sweep_maps
from abn_torchrl.modules import AttentionBranch, ExplainedQNetwork, NavQNetwork, make_explained_policy
from abn_torchrl.record import plot_learning_curves, read_csv_scalars


@dataclass
class DistillJob(StageJob):
    """What a distillation reads: the DQN, the ``distill`` and ``maps`` groups, and the seed of the episodes,
    random actions, split and branch init (the app's config, or the pipeline's sub-trees)."""

    dqn_checkpoint: str
    distill: DictConfig
    maps: DictConfig
    seed: int
    torch_threads: int = 1


def write_maps(dqn: NavQNetwork, branch: AttentionBranch, val: TensorDictBase, env_cfg: dict, cfg: DistillJob,
               run_dir: Path) -> dict:  # fmt: skip
    """Per-action averages, the sub-goal sweep and a rollout GIF per layout under ``run_dir/maps``."""
    maps_dir, input_type = run_dir / "maps", env_cfg["input"]
    policy = make_explained_policy(dqn, branch, cfg.distill.map_variant)
    with torch.no_grad():
        out = torch.cat([policy(chunk.select("image", "subgoal_features").clone()) for chunk in val.split(1024)])
    per_action = save_per_action_average(maps_dir / "per_action_average.png", out["image"].numpy(),
                                         out["attention_map"].numpy(), out["action"].numpy(), input_type)  # fmt: skip

    picks = sweep_picks(val["collector", "traj_ids"], cfg.maps.sweep_images)
    images = val["image"][picks]
    maps, actions = sweep_maps(ExplainedQNetwork(dqn, branch, cfg.distill.map_variant).eval(), images,
                               val["subgoal_features"][picks], cfg.maps.sweep_distance_m,
                               env_cfg.get("subgoal_max_distance", 2.0))  # fmt: skip
    labels = [f"sub-goal {label}" for label in SWEEP_ANGLES]
    save_subgoal_sweep(maps_dir / "subgoal_sweep.png", images.numpy(), torch.stack(list(maps.values()), 1).numpy(),
                       labels, torch.stack(list(actions.values()), 1).numpy(), input_type)  # fmt: skip

    for i, layout_name in enumerate(env_cfg["layout"]):
        env = make_env(env_cfg | {"max_steps": cfg.maps.gif_max_steps, "layout": [layout_name]})
        with torch.no_grad():
            rollout = rollout_episode(env, policy, cfg.seed + 10_000 + i)
        nav = base_env(env)
        episode = nav.episode
        save_rollout_gif(maps_dir / f"rollout_{episode.world.layout.name}.gif", nav.core.layouts_so_far(),
                         trajectory_poses(rollout), rollout["image"].numpy(), rollout["attention_map"].numpy(),
                         rollout["action"].numpy(), input_type, episode_overlay(episode))  # fmt: skip
    return per_action


def distill(cfg: DistillJob, run_dir: Path) -> dict:
    """Distil a branch on ``cfg.dqn_checkpoint`` into ``run_dir``; returns what ``distill.json`` holds."""
    torch.set_num_threads(cfg.torch_threads)
    dqn, train_cfg = load_one_frame_dqn(cfg.dqn_checkpoint)
    dqn.requires_grad_(False)
    env_cfg = deployed_env(train_cfg)
    data = collect_dataset(dqn, env_cfg, cfg.distill.frames, cfg.distill.epsilon, cfg.seed)
    train, val = split_by_episode(data, cfg.distill.val_fraction, cfg.seed)
    branch, history = train_branch(dqn, train, val, cfg.distill, cfg.seed,
                                   CSVLogger(exp_name="distill", log_dir=str(run_dir / "logs")))  # fmt: skip
    plot_learning_curves(read_csv_scalars(run_dir / "logs"), run_dir / "distill_curves.png",
                         ["train_loss", "val_agreement", "lr"], title="attention branch", x_label="epoch")  # fmt: skip
    save_checkpoint(run_dir / "checkpoints" / "attention_branch.pt", {
        "kind": "attention_branch", "branch": branch.state_dict(), "hidden": list(cfg.distill.hidden),
        "dqn_checkpoint": cfg.dqn_checkpoint, "config": {"distill": OmegaConf.to_container(cfg.distill, resolve=True),
                                                         "maps": OmegaConf.to_container(cfg.maps, resolve=True),
                                                         "seed": cfg.seed},
    })  # fmt: skip
    result = {"dqn_checkpoint": str(cfg.dqn_checkpoint), "input": env_cfg["input"], "train_states": len(train),
              "validation": validation_metrics(branch, val), "history": history}  # fmt: skip
    result["attention_by_action"] = write_maps(dqn, branch, val, env_cfg, cfg, run_dir)
    write_text_atomic(run_dir / "distill.json", json.dumps(result, indent=2))
    return result


def validate(cfg: DictConfig) -> None:
    """The app's own keys (the ``distill`` and ``maps`` groups have their schemas)."""
    require_positive_int(cfg.torch_threads, "torch_threads")


@hydra.main(config_path=str(CONF_DIR), config_name="distill", version_base="1.3")
def main(cfg: DictConfig) -> None:
    result, run_dir = run_app(cfg, validate, lambda cfg, run_dir: distill(DistillJob.from_config(cfg), run_dir))
    v = result["validation"]
    print(f"validation agreement with the DQN {v['agreement']:.3f} on {v['states']} states; results in {run_dir}")


if __name__ == "__main__":
    main()
