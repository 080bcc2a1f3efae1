"""Distilling an attention branch on a frozen DQN: the states it visits (epsilon-greedy, through a torchrl
collector, with its Q-values and feature maps), their split by episode, and the branch's training with
AttentionBranchLoss and its validation. The distill app writes the checkpoint and the figures."""

from __future__ import annotations

from functools import partial

import numpy as np
import torch
from omegaconf import DictConfig
from tensordict import TensorDictBase
from tensordict.nn import TensorDictSequential
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.modules import EGreedyModule
from torchrl.record.loggers import Logger
from tqdm import tqdm

from abn_torchrl.envs import make_env
from abn_torchrl.envs.core import ACTION_NAMES
from abn_torchrl.modules import AttentionBranch, NavQNetwork, make_q_actor
from abn_torchrl.objectives import AttentionBranchLoss

DATASET_KEYS = ["image", "subgoal_features", "action_value", ("collector", "traj_ids")]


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
    """Train and validation states, ``val_fraction`` of the episodes (at least one) held out whole."""
    episodes = data["collector", "traj_ids"].unique()
    generator = torch.Generator().manual_seed(seed)
    shuffled = episodes[torch.randperm(len(episodes), generator=generator)]
    n_val = max(1, round(val_fraction * len(episodes)))
    is_val = torch.isin(data["collector", "traj_ids"], shuffled[:n_val])
    return data[~is_val], data[is_val]


def sweep_picks(traj_ids: torch.Tensor, n: int) -> torch.Tensor:
    """Indices of the middle state of up to ``n`` episodes spread over the set (one image per episode)."""
    episodes = traj_ids.unique()
    chosen = episodes[torch.linspace(0, len(episodes) - 1, min(n, len(episodes))).round().long().unique()]
    return torch.stack([torch.nonzero(traj_ids == e)[:, 0].median() for e in chosen])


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


def train_branch(dqn: NavQNetwork, train: TensorDictBase, val: TensorDictBase, d: DictConfig, seed: int,
                 logger: Logger | None = None) -> tuple[AttentionBranch, list[dict]]:  # fmt: skip
    """SGD with momentum on a new branch only, with the ``distill`` settings ``d`` from ``seed``; returns the
    branch (eval mode) and the per-epoch history, each epoch also logged to ``logger`` if given."""
    torch.manual_seed(seed)
    branch = AttentionBranch(dqn.feature_channels, n_actions=3, hidden=tuple(d.hidden))
    loss = AttentionBranchLoss(branch, d.temperature)
    optimizer = torch.optim.SGD(loss.parameters(), lr=d.lr, momentum=d.momentum, weight_decay=d.weight_decay)
    schedule = torch.optim.lr_scheduler.MultiStepLR(optimizer, milestones=list(d.milestones), gamma=0.1)
    history = []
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
        if logger is not None:
            for name in ("train_loss", "val_agreement", "lr"):
                logger.log_scalar(name, history[-1][name], step=epoch + 1)
        progress.set_postfix(loss=f"{history[-1]['train_loss']:.3f}", val_agreement=f"{metrics['agreement']:.3f}")
    return branch.eval(), history
