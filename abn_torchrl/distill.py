"""``python -m abn_torchrl.distill dqn_checkpoint=PATH``: the attention branch on a frozen DQN.

Collect states by running the DQN (greedy plus a small epsilon) with a torchrl collector -> store
image, sub-goal, Q-values and the DQN's feature map in a torchrl storage -> split by episode -> train
only the branch with AttentionBranchLoss (SGD + momentum, the paper's step schedule) -> write the
branch checkpoint, ``distill.json`` and the map figures under ``maps/``.
"""

from __future__ import annotations

import json
import math
from functools import partial
from pathlib import Path

import hydra
import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictSequential
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.modules import EGreedyModule
from torchrl.record import CSVLogger
from tqdm import tqdm

from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import load_checkpoint, load_state, save_checkpoint
from abn_torchrl.config import ConfigError, require_choices, require_collected_frames, require_positive_int
from abn_torchrl.envs import make_env
from abn_torchrl.envs.core import ACTION_NAMES
from abn_torchrl.envs.evaluation import base_env, rollout_episode, trajectory_poses
from abn_torchrl.explain.figures import save_per_action_average, save_rollout_gif, save_subgoal_sweep
from abn_torchrl.modules import MAP_VARIANTS, AttentionBranch, NavQNetwork, make_explained_policy, make_q_actor
from abn_torchrl.objectives import AttentionBranchLoss
from abn_torchrl.record import plot_learning_curves, read_csv_scalars
from abn_torchrl.train_dqn import load_dqn_network
from abn_torchrl.transforms import SubgoalEncoding

DATASET_KEYS = ["image", "subgoal_features", "action_value", ("collector", "traj_ids")]


def validate(cfg: DictConfig) -> None:
    d = cfg.distill
    for key in ("epochs", "batch_size"):
        require_positive_int(d[key], f"distill.{key}")
    require_collected_frames(d.frames, "distill.frames")
    for width in d.hidden:
        require_positive_int(width, "distill.hidden")
    require_positive_int(cfg.maps.gif_max_steps, "maps.gif_max_steps")
    for key in ("lr", "momentum"):
        if not d[key] > 0:
            raise ConfigError(f"distill.{key} must be positive, got {d[key]!r}")
    if not 0 < d.val_fraction < 1:
        raise ConfigError(f"distill.val_fraction must be in (0, 1), got {d.val_fraction}")
    if not 0 <= d.epsilon <= 1:
        raise ConfigError(f"distill.epsilon must be in [0, 1], got {d.epsilon}")
    require_choices([d.map_variant], MAP_VARIANTS, "distill.map_variant")
    require_positive_int(cfg.maps.sweep_images, "maps.sweep_images")


def collect_dataset(dqn: NavQNetwork, env_cfg: dict, frames: int, epsilon: float, seed: int) -> TensorDictBase:
    """States visited by the DQN (epsilon-greedy) with its Q-values and feature maps; the same
    ``seed`` gives the same states (it also seeds torch's global generator, which the random
    actions draw from)."""
    torch.manual_seed(seed)
    actor = make_q_actor(dqn)
    policy = TensorDictSequential(actor, EGreedyModule(actor.spec, eps_init=epsilon, eps_end=epsilon))
    collector = Collector(partial(make_env, env_cfg), policy, create_env_kwargs={"seed": seed},
                          frames_per_batch=min(500, frames), total_frames=frames,
                          auto_register_policy_transforms=False)  # fmt: skip
    storage = TensorDictReplayBuffer(storage=LazyTensorStorage(frames))
    with torch.no_grad(), tqdm(total=frames, desc="distill: collect states", unit="frame") as progress:
        for batch in collector:
            storage.extend(batch.select(*DATASET_KEYS).reshape(-1))
            progress.update(batch.numel())
    collector.shutdown()
    data = storage[:]
    with torch.no_grad():
        data["dqn_features"] = torch.cat([dqn.features(c["image"], c["subgoal_features"]) for c in data.split(1024)])
    return data


def split_by_episode(data: TensorDictBase, val_fraction: float, seed: int) -> tuple[TensorDictBase, TensorDictBase]:
    episodes = data["collector", "traj_ids"].unique()
    generator = torch.Generator().manual_seed(seed)
    shuffled = episodes[torch.randperm(len(episodes), generator=generator)]
    n_val = max(1, round(val_fraction * len(episodes)))
    is_val = torch.isin(data["collector", "traj_ids"], shuffled[:n_val])
    return data[~is_val], data[is_val]


@torch.no_grad()
def validation_metrics(branch: AttentionBranch, data: TensorDictBase) -> dict:
    """Top-1 agreement with the DQN, KL(softmax(Q) || branch), and agreement per DQN action."""
    branch.eval()
    logits = torch.cat([branch(chunk["dqn_features"])[0] for chunk in data.split(1024)])
    q_values = data["action_value"]
    label, predicted = q_values.argmax(-1), logits.argmax(-1)
    kl = torch.nn.functional.kl_div(logits.log_softmax(-1), q_values.log_softmax(-1), log_target=True,
                                    reduction="batchmean")  # fmt: skip
    per_action = {}
    for a, name in enumerate(ACTION_NAMES):
        chosen = label == a
        agreement = float((predicted[chosen] == a).float().mean()) if chosen.any() else None
        per_action[name] = {"states": int(chosen.sum()), "agreement": agreement}
    return {"agreement": float((predicted == label).float().mean()), "kl_softmax_q_to_branch": float(kl),
            "per_action": per_action, "states": len(label)}  # fmt: skip


def train_branch(dqn: NavQNetwork, train: TensorDictBase, val: TensorDictBase, cfg: DictConfig, run_dir: Path):
    """SGD with momentum on the branch only; returns the branch and the per-epoch history."""
    d = cfg.distill
    torch.manual_seed(cfg.seed)
    branch = AttentionBranch(dqn.feature_channels, n_actions=3, hidden=tuple(d.hidden))
    loss = AttentionBranchLoss(branch)
    optimizer = torch.optim.SGD(loss.parameters(), lr=d.lr, momentum=d.momentum, weight_decay=d.weight_decay)
    schedule = torch.optim.lr_scheduler.MultiStepLR(optimizer, milestones=list(d.milestones), gamma=0.1)
    history, logger = [], CSVLogger(exp_name="distill", log_dir=str(run_dir / "logs"))
    progress = tqdm(range(d.epochs), desc="distill: train branch", unit="epoch")
    for epoch in progress:
        branch.train()
        order = torch.randperm(len(train))
        losses = []
        for start in range(0, len(train), d.batch_size):
            out = loss(train[order[start : start + d.batch_size]])
            optimizer.zero_grad()
            out["loss_attention"].backward()
            optimizer.step()
            losses.append(out["loss_attention"].item())
        schedule.step()
        metrics = validation_metrics(branch, val)
        history.append({"epoch": epoch + 1, "train_loss": float(np.mean(losses)), "val_agreement": metrics["agreement"],
                        "lr": optimizer.param_groups[0]["lr"]})  # fmt: skip
        for name in ("train_loss", "val_agreement", "lr"):
            logger.log_scalar(name, history[-1][name], step=epoch + 1)
        progress.set_postfix(loss=f"{history[-1]['train_loss']:.3f}", val_agreement=f"{metrics['agreement']:.3f}")
    plot_learning_curves(read_csv_scalars(run_dir / "logs"), run_dir / "distill_curves.png",
                         ["train_loss", "val_agreement", "lr"], title="attention branch", x_label="epoch")  # fmt: skip
    save_checkpoint(run_dir / "checkpoints" / "attention_branch.pt", {
        "kind": "attention_branch", "branch": branch.state_dict(), "hidden": list(d.hidden),
        "dqn_checkpoint": str(cfg.dqn_checkpoint), "config": OmegaConf.to_container(cfg, resolve=True),
    })  # fmt: skip
    return branch.eval(), history


def load_branch(path: str | Path, dqn: NavQNetwork) -> AttentionBranch:
    state = load_checkpoint(path, "attention_branch")
    branch = AttentionBranch(dqn.feature_channels, n_actions=3, hidden=tuple(state["hidden"]))
    load_state(branch, state["branch"], "attention branch", path)
    return branch.eval()


def sweep_picks(traj_ids: torch.Tensor, n: int) -> torch.Tensor:
    """Indices of the middle state of up to ``n`` episodes spread over the set (one image per episode)."""
    episodes = traj_ids.unique()
    chosen = episodes[torch.linspace(0, len(episodes) - 1, min(n, len(episodes))).round().long().unique()]
    return torch.stack([torch.nonzero(traj_ids == e)[:, 0].median() for e in chosen])


def write_maps(dqn: NavQNetwork, branch: AttentionBranch, val: TensorDictBase, env_cfg: dict, cfg: DictConfig,
               run_dir: Path) -> dict:  # fmt: skip
    """Per-action averages, the sub-goal sweep and a rollout GIF per layout under ``run_dir/maps``."""
    maps_dir, input_type = run_dir / "maps", env_cfg["input"]
    policy = make_explained_policy(dqn, branch, cfg.distill.map_variant)
    with torch.no_grad():
        out = torch.cat([policy(chunk.select("image", "subgoal_features").clone()) for chunk in val.split(1024)])
    per_action = save_per_action_average(maps_dir / "per_action_average.png", out["image"].numpy(),
                                         out["attention_map"].numpy(), out["action"].numpy(), input_type)  # fmt: skip

    encode = SubgoalEncoding(env_cfg.get("subgoal_max_distance", 2.0))
    labels = ["angle 0 (ahead)", "+pi/4 (front left)", "-pi/4 (front right)"]
    angles = [0.0, math.pi / 4, -math.pi / 4]
    picks = sweep_picks(val["collector", "traj_ids"], cfg.maps.sweep_images)
    images, kept = val["image"][picks], val["subgoal_features"][picks, 2:]  # kept: e.g. the previous action
    sweeps, sweep_actions = [], []
    with torch.no_grad():
        for angle in angles:
            raw = torch.tensor([angle, cfg.maps.sweep_distance_m]).expand(len(images), 2)
            encoded = encode(TensorDict({"subgoal": raw}, [len(images)]))["subgoal_features"]
            encoded = torch.cat([encoded, kept], dim=-1)
            result = policy(TensorDict({"image": images, "subgoal_features": encoded}, [len(images)]))
            sweeps.append(result["attention_map"])
            sweep_actions.append(result["action"])
    save_subgoal_sweep(maps_dir / "subgoal_sweep.png", images.numpy(), torch.stack(sweeps, 1).numpy(),
                       labels, torch.stack(sweep_actions, 1).numpy(), input_type)  # fmt: skip

    for i, layout_name in enumerate(env_cfg["layout"]):
        env = make_env(env_cfg | {"max_steps": cfg.maps.gif_max_steps, "layout": [layout_name]})
        with torch.no_grad():
            rollout = rollout_episode(env, policy, cfg.seed + 10_000 + i)
        episode = base_env(env).episode
        poses = trajectory_poses(rollout)
        save_rollout_gif(maps_dir / f"rollout_{episode.world.layout.name}.gif", episode.world.layout, poses,
                         rollout["image"].numpy(), rollout["attention_map"].numpy(), rollout["action"].numpy(),
                         input_type, {"start": episode.start, "goal": episode.goal, "path": episode.path,
                                      "subgoals": episode.subgoals})  # fmt: skip
    return per_action


def distill(cfg: DictConfig, run_dir: Path) -> dict:
    torch.set_num_threads(cfg.torch_threads)
    dqn, train_cfg = load_dqn_network(cfg.dqn_checkpoint)
    dqn.requires_grad_(False)
    env_cfg = OmegaConf.to_container(train_cfg.env, resolve=True)
    data = collect_dataset(dqn, env_cfg, cfg.distill.frames, cfg.distill.epsilon, cfg.seed)
    train, val = split_by_episode(data, cfg.distill.val_fraction, cfg.seed)
    branch, history = train_branch(dqn, train, val, cfg, run_dir)
    result = {"dqn_checkpoint": str(cfg.dqn_checkpoint), "input": env_cfg["input"], "train_states": len(train),
              "validation": validation_metrics(branch, val), "history": history}  # fmt: skip
    result["attention_by_action"] = write_maps(dqn, branch, val, env_cfg, cfg, run_dir)
    write_text_atomic(run_dir / "distill.json", json.dumps(result, indent=2))
    return result


@hydra.main(config_path="../conf", config_name="distill", version_base="1.3")
def main(cfg: DictConfig) -> None:
    result, run_dir = run_app(cfg, validate, distill)
    v = result["validation"]
    print(f"validation agreement with the DQN {v['agreement']:.3f} on {v['states']} states; results in {run_dir}")


if __name__ == "__main__":
    main()
