"""``python -m abn_torchrl.train_segnet``: the SegNet that gives the real proxy its semantic input.

Render labelled real-proxy views from poses along scripted-follower paths (the stand-in for the
paper's 652 hand-annotated photos) -> train the SegNet with the paper's augmentations (horizontal
flip, crop, contrast change, added noise) -> per-class IoU on held-out real-proxy views and on the
same poses in the sim look -> ``checkpoints/segnet.pt``, ``segnet.json``, ``segnet_predictions.png``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from pathlib import Path

import hydra
import numpy as np
import torch
import torch.nn.functional as F
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from abn_torchrl.agents import view_seeds
from abn_torchrl.app import run_app
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import save_checkpoint
from abn_torchrl.config import CONF_DIR, ConfigError, StageJob, require_disjoint_seeds, require_positive_int
from abn_torchrl.envs import HomeNavEnv, follow_episode
from abn_torchrl.envs.evaluation import trajectory_poses
from abn_torchrl.envs.factory import split_env_config
from abn_torchrl.envs.real_proxy import require_held_out_look
from abn_torchrl.modules import SegNet
from abn_torchrl.scene import SEMANTIC_CLASSES
from abn_torchrl.scene.ego_views import colorize_semantic, save_ego_strip

# episode seeds below this belong to the DQN: training (from 0), its periodic evaluation (1e6),
# the navigation trials in sim and in the real proxy (2e6) and the attention-branch data (3e6)
FIRST_SEGNET_SEED = 4_000_000


def validate(cfg: DictConfig | SegNetJob) -> None:
    """What the ``segnet`` schema cannot check alone: the views' env, image size and episode seeds."""
    s = cfg.segnet
    env_config, _ = split_env_config(data_env_config(cfg))
    require_held_out_look(env_config.appearance)
    require_positive_int(cfg.torch_threads, "torch_threads")
    divisor = 2 ** len(s.channels)
    if env_config.image_size % divisor:
        raise ConfigError(f"env.image_size ({env_config.image_size}) must divide by 2 ** len(segnet.channels) "
                          f"= {divisor}")  # fmt: skip
    ranges = view_seeds(s)
    for key, seeds in ranges.items():
        if seeds.start < FIRST_SEGNET_SEED:
            raise ConfigError(f"{key} ({seeds.start}) must be at least {FIRST_SEGNET_SEED}: lower episode seeds belong "
                              "to DQN training and the navigation trials")  # fmt: skip
    # the held-out views must come from other episodes than the training views
    require_disjoint_seeds("segnet.val_seed", ranges["segnet.val_seed"],
                           {"segnet.train_seed": ranges["segnet.train_seed"]})  # fmt: skip


def data_env_config(cfg: DictConfig | SegNetJob) -> dict:
    """The env the SegNet's views come from: ``env`` with the real proxy's keys set over it."""
    return OmegaConf.to_container(OmegaConf.merge(cfg.env, cfg.real_proxy.env), resolve=True)


def render_views(
    env_cfg: dict, n_images: int, seed: int, frame_stride: int, yaw_jitter_deg: float, desc: str = "render"
) -> tuple[torch.Tensor, torch.Tensor]:
    """``n_images`` labelled ego views (rgb uint8 (N, H, W, 3), classes uint8 (N, H, W)).

    Episodes ``seed, seed + 1, ...`` are driven by the scripted follower; every ``frame_stride``-th
    pose along each trajectory is rendered with its heading turned by up to +-``yaw_jitter_deg``,
    as a robot that strays from its path would see the room. Same arguments give the same poses
    in any appearance.
    """
    config, _ = split_env_config(env_cfg)
    options = {f.name: getattr(config, f.name) for f in dataclasses.fields(config)} | {"sensors": ("semantic",)}
    env = HomeNavEnv(**options)
    pose_rng, noise_rng = np.random.default_rng([seed, 0]), np.random.default_rng([seed, 1])
    rgb, labels = [], []
    with tqdm(total=n_images, desc=desc, unit="image") as progress:
        episode_seed = seed
        while len(rgb) < n_images:
            poses = trajectory_poses(follow_episode(env, episode_seed))[::frame_stride]
            episode_seed += 1
            for x, y, yaw in poses[: n_images - len(rgb)]:
                yaw += math.radians(pose_rng.uniform(-yaw_jitter_deg, yaw_jitter_deg))
                view = env.renderer.render((float(x), float(y), float(yaw)), ("rgb", "semantic"), noise_rng)
                rgb.append(view["rgb"])
                labels.append(view["semantic"])
                progress.update()
    env.close()
    return torch.from_numpy(np.stack(rgb)), torch.from_numpy(np.stack(labels))


def augment(images: torch.Tensor, labels: torch.Tensor, aug: DictConfig, generator: torch.Generator):
    """The paper's augmentations, each drawn per sample: horizontal flip, crop (resized back),
    contrast change around the image mean, added Gaussian noise. Images (N, 3, H, W) in [0, 1]."""
    n, _, h, w = images.shape
    images, labels = images.clone(), labels.clone()

    def draw(p: float) -> torch.Tensor:
        return torch.rand(n, generator=generator) < p

    flip = draw(aug.flip)
    images[flip], labels[flip] = images[flip].flip(-1), labels[flip].flip(-1)
    for i in torch.nonzero(draw(aug.crop))[:, 0].tolist():
        scale = aug.crop_min_scale + (1 - aug.crop_min_scale) * torch.rand(1, generator=generator).item()
        ch, cw = max(1, round(h * scale)), max(1, round(w * scale))
        top = int(torch.randint(h - ch + 1, (1,), generator=generator))
        left = int(torch.randint(w - cw + 1, (1,), generator=generator))
        crop = images[i : i + 1, :, top : top + ch, left : left + cw]
        images[i] = F.interpolate(crop, size=(h, w), mode="bilinear", align_corners=False)[0]
        crop = labels[i : i + 1, None, top : top + ch, left : left + cw].float()
        labels[i] = F.interpolate(crop, size=(h, w), mode="nearest")[0, 0].long()
    low, high = aug.contrast_range
    factor = torch.where(draw(aug.contrast), low + (high - low) * torch.rand(n, generator=generator), 1.0)
    mean = images.mean(dim=(1, 2, 3), keepdim=True)
    images = (images - mean) * factor[:, None, None, None] + mean
    std = torch.where(draw(aug.noise), aug.noise_std * torch.rand(n, generator=generator), 0.0)
    images = images + std[:, None, None, None] * torch.randn(images.shape, generator=generator)
    return images.clamp(0.0, 1.0), labels


def to_input(rgb: torch.Tensor) -> torch.Tensor:
    return rgb.movedim(-1, 1).to(torch.float32) / 255.0


def confusion(predicted: torch.Tensor, target: torch.Tensor, n_classes: int) -> torch.Tensor:
    """(n_classes, n_classes) pixel counts: row the true class, column the predicted one."""
    index = target.reshape(-1).long() * n_classes + predicted.reshape(-1).long()
    return torch.bincount(index, minlength=n_classes**2).reshape(n_classes, n_classes)


def iou_metrics(matrix: torch.Tensor) -> dict:
    """Per-class IoU (TP / (TP + FP + FN)) over a whole set, their mean (mIoU) and pixel accuracy."""
    tp = matrix.diag().double()
    iou = tp / (matrix.sum(0) + matrix.sum(1) - matrix.diag()).double().clamp(min=1)
    return {
        "iou": {name: float(v) for name, v in zip(SEMANTIC_CLASSES, iou, strict=True)},
        "miou": float(iou.mean()),
        "pixel_accuracy": float(tp.sum() / matrix.sum()),
    }


def predict(net: SegNet, rgb: torch.Tensor, batch_size: int = 64) -> torch.Tensor:
    net.eval()
    return torch.cat([net.predict(chunk) for chunk in rgb.split(batch_size)])


def score(net: SegNet, rgb: torch.Tensor, labels: torch.Tensor) -> dict:
    return iou_metrics(confusion(predict(net, rgb), labels, net.n_classes))


def train_segnet(net: SegNet, rgb: torch.Tensor, labels: torch.Tensor, s: DictConfig, seed: int,
                 val: tuple[torch.Tensor, torch.Tensor] | None = None) -> list[dict]:  # fmt: skip
    """Adam on per-pixel cross-entropy over augmented batches for ``s.epochs`` epochs; returns the
    per-epoch mean loss (and the validation mIoU when ``val`` is given)."""
    optimizer = torch.optim.Adam(net.parameters(), lr=s.lr, weight_decay=s.weight_decay)
    generator = torch.Generator().manual_seed(seed)
    images, history = to_input(rgb), []
    for epoch in (bar := tqdm(range(s.epochs), desc="train segnet", unit="epoch")):
        net.train()
        losses = []
        for batch in torch.randperm(len(images), generator=generator).split(s.batch_size):
            x, y = augment(images[batch], labels[batch].long(), s.augment, generator)
            loss = F.cross_entropy(net(x), y)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
        entry = {"epoch": epoch + 1, "loss": float(np.mean(losses))}
        if val is not None:
            entry["val_miou"] = score(net, *val)["miou"]
        history.append(entry)
        bar.set_postfix({k: round(v, 4) for k, v in entry.items() if k != "epoch"})
    return history


def build_segnet(s: DictConfig) -> SegNet:
    return SegNet(n_classes=len(SEMANTIC_CLASSES), channels=tuple(s.channels), convs_per_stage=s.convs_per_stage)


def save_prediction_grid(filename: Path, net: SegNet, sets: dict[str, tuple[torch.Tensor, torch.Tensor]], n: int):
    """Rows RGB / prediction / ground truth for ``n`` images of each set, side by side."""
    rows = {}
    for name, (rgb, labels) in sets.items():
        picks = torch.linspace(0, len(rgb) - 1, min(n, len(rgb))).round().long()
        predicted = predict(net, rgb[picks])
        rows[f"{name} rgb"] = list(rgb[picks].numpy())
        rows[f"{name} SegNet"] = [colorize_semantic(p) for p in predicted.numpy()]
        rows[f"{name} truth"] = [colorize_semantic(t) for t in labels[picks].numpy()]
    save_ego_strip(filename, rows)


@dataclasses.dataclass
class SegNetJob(StageJob):
    """What a SegNet training reads: the views' ``env`` with the ``real_proxy`` keys set over it, the ``segnet``
    group, and the seed of its weights, batches and augmentations (the app's config, or the pipeline's)."""

    env: DictConfig
    real_proxy: DictConfig
    segnet: DictConfig
    seed: int
    torch_threads: int = 1


def run(cfg: SegNetJob, run_dir: Path) -> dict:
    """Render the views, train the SegNet and score it into ``run_dir``; returns what ``segnet.json`` holds."""
    torch.set_num_threads(cfg.torch_threads)
    torch.manual_seed(cfg.seed)
    s = cfg.segnet
    env_cfg = data_env_config(cfg)
    sim_cfg = env_cfg | {"appearance": "sim"}
    started = time.perf_counter()
    train_set = render_views(env_cfg, s.train_images, s.train_seed, s.frame_stride, s.yaw_jitter_deg, "render train")
    val_real = render_views(env_cfg, s.val_images, s.val_seed, s.frame_stride, s.yaw_jitter_deg, "render held-out")
    val_sim = render_views(sim_cfg, s.val_images, s.val_seed, s.frame_stride, s.yaw_jitter_deg, "render sim")
    render_seconds = time.perf_counter() - started
    net = build_segnet(s)
    started = time.perf_counter()
    history = train_segnet(net, *train_set, s, cfg.seed, val=val_real if s.track_val else None)
    train_seconds = time.perf_counter() - started
    checkpoint = save_checkpoint(run_dir / "checkpoints" / "segnet.pt", {
        "kind": "segnet", "state": net.state_dict(), "n_classes": net.n_classes, "channels": list(net.channels),
        "convs_per_stage": net.convs_per_stage, "image_size": int(train_set[0].shape[1]),
        "config": {"seed": cfg.seed, **{group: OmegaConf.to_container(getattr(cfg, group), resolve=True)
                                        for group in ("env", "real_proxy", "segnet")}},
    })  # fmt: skip
    result = {
        "checkpoint": str(checkpoint),
        "real_heldout": score(net, *val_real),
        "sim": score(net, *val_sim),
        "train_real": score(net, *train_set),
        "images": {"train": len(train_set[0]), "held_out": len(val_real[0]), "image_size": int(train_set[0].shape[1])},
        "episode_seeds": {"train_from": s.train_seed, "held_out_from": s.val_seed},
        "parameters": sum(p.numel() for p in net.parameters()),
        "render_seconds": round(render_seconds, 1),
        "train_seconds": round(train_seconds, 1),
        "history": history,
    }
    save_prediction_grid(run_dir / "segnet_predictions.png", net, {"real": val_real, "sim": val_sim}, s.grid_images)
    write_text_atomic(run_dir / "segnet.json", json.dumps(result, indent=2))
    return result


@hydra.main(config_path=str(CONF_DIR), config_name="train_segnet", version_base="1.3")
def main(cfg: DictConfig) -> None:
    result, run_dir = run_app(cfg, validate, lambda cfg, run_dir: run(SegNetJob.from_config(cfg), run_dir))
    real, sim = result["real_heldout"], result["sim"]
    print(f"SegNet mIoU: held-out real proxy {real['miou']:.3f}, sim {sim['miou']:.3f}; results in {run_dir}")


if __name__ == "__main__":
    main()
