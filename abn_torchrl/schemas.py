"""Typed schemas of the config groups, registered in Hydra's ConfigStore.

Each group's YAML (``conf/<group>/*.yaml``) lists its schema first in its defaults, so Hydra checks
types and unknown keys while it composes (``train.lr=abc`` or ``train.lrr=0.1`` stop there, naming
the key), and :func:`checked` builds the dataclass at start-up, whose ``__post_init__`` checks the
ranges: either way one error naming the key, before any work. Checks that need another group or a
checkpoint stay in the apps' ``validate``.
"""

from __future__ import annotations

import importlib.util
import os
from dataclasses import asdict, dataclass, fields
from typing import Any, TypeVar

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from abn_torchrl.config import (
    ConfigError,
    require_choices,
    require_collected_frames,
    require_number,
    require_ordered_seeds,
    require_positive_int,
)

Schema = TypeVar("Schema")


def checked(schema: type[Schema], node: DictConfig | dict, key: str) -> Schema:
    """``node`` (the config at ``key``) as a ``schema`` instance: types, unknown keys and ranges checked,
    whether the node came from Hydra (already typed) or from a checkpoint; :class:`ConfigError` names the key."""
    try:
        values = OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node
        return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(schema), values))
    except OmegaConfBaseException as err:
        raise ConfigError(f"{key}.{err.full_key}: {err.msg}") from None
    except ValueError as err:  # a __post_init__ check: its message starts with the key
        raise ConfigError(str(err)) from None


def _positive(schema: object, group: str, names: str) -> None:
    for name in names.split():
        require_positive_int(getattr(schema, name), f"{group}.{name}")


def _above_zero(schema: object, group: str, names: str) -> None:
    for name in names.split():
        if not require_number(getattr(schema, name), f"{group}.{name}") > 0:
            raise ValueError(f"{group}.{name} must be positive, got {getattr(schema, name)!r}")


def _milestones(milestones: list[int], epochs: int, key: str, epochs_key: str) -> None:
    for m in milestones:
        require_positive_int(m, key)
    if milestones != sorted(set(milestones)) or (milestones and milestones[-1] >= epochs):
        raise ValueError(f"{key} must be increasing epochs below {epochs_key} ({epochs}), got {milestones}")


@dataclass
class SeedsConfig:
    """``conf/seeds``: where every stage's episodes start (non-negative, increasing in this order)."""

    train: int = MISSING
    periodic_eval: int = MISSING
    navigation: int = MISSING
    distill: int = MISSING
    segnet_train: int = MISSING
    segnet_val: int = MISSING
    explain: int = MISSING
    demos: int = MISSING

    def __post_init__(self) -> None:
        require_ordered_seeds({f.name: getattr(self, f.name) for f in fields(self)})


@dataclass
class RayConfig:
    """``train.ray``: torchrl's RayCollector, one actor per worker (checked by :class:`TrainConfig`)."""

    address: str | None = MISSING
    num_cpus: int | None = MISSING
    cpus_per_worker: float = MISSING
    start_timeout_s: float = MISSING
    runtime_env: dict[str, Any] | None = MISSING


@dataclass
class DemosConfig:
    """``train.demos``: DQfD's demonstrations by a scripted teacher (checked by :class:`TrainConfig`)."""

    frames: int = MISSING
    teacher: str = MISSING
    ratio: float = MISSING
    margin: float = MISSING
    weight: float = MISSING
    pretrain_updates: int = MISSING


@dataclass
class TeacherLabelsConfig:
    """``train.teacher_labels``: the geodesic teacher's action as a label of every replayed state (DAgger)."""

    weight: float = MISSING
    margin: float = MISSING
    anneal_frames: int = MISSING
    forward_tolerance_m: float = MISSING


@dataclass
class TrainConfig:
    """``conf/train``: the DQN's training (``python -m abn_torchrl.train_dqn``; see ``conf/train/dqn.yaml``)."""

    frames: int = MISSING
    init_from: str | None = MISSING
    max_minutes: float | None = MISSING
    num_workers: int = MISSING
    collector: str = MISSING
    ray: RayConfig = MISSING
    frames_per_batch: int = MISSING
    buffer_size: int = MISSING
    replay_images: str = MISSING
    image_shift: int = MISSING
    batch_size: int = MISSING
    learning_starts: int = MISSING
    sequence_length: int = MISSING
    sequence_warmup: int = MISSING
    sequence_replay: bool = MISSING
    updates_per_batch: int = MISSING
    lr: float = MISSING
    gamma: float = MISSING
    n_steps: int = MISSING
    double_dqn: bool = MISSING
    prioritized_replay: bool = MISSING
    priority_alpha: float = MISSING
    priority_beta: float = MISSING
    loss: str = MISSING
    target_update: str = MISSING
    target_update_interval: int = MISSING
    soft_update_tau: float = MISSING
    grad_clip: float = MISSING
    td_weight: float = MISSING
    eps_init: float = MISSING
    eps_end: float = MISSING
    eps_frames: int = MISSING
    eval_every_frames: int = MISSING
    eval_episodes: int = MISSING
    select_top_k: int = MISSING
    select_episodes: int = MISSING
    select_last: bool = MISSING
    checkpoint_every_frames: int = MISSING
    logger: str = MISSING
    torch_threads: int = MISSING
    stall_limit: int = MISSING
    stall_penalty: float = MISSING
    save_replay: bool = MISSING
    demos: DemosConfig = MISSING
    teacher_labels: TeacherLabelsConfig = MISSING

    def __post_init__(self) -> None:
        from abn_torchrl.collectors import COLLECTORS

        _positive(self, "train", "frames num_workers frames_per_batch buffer_size batch_size updates_per_batch "
                                 "target_update_interval eval_every_frames eval_episodes checkpoint_every_frames "
                                 "torch_threads eps_frames n_steps")  # fmt: skip
        _above_zero(self, "train", "lr grad_clip soft_update_tau")
        if self.sequence_length < 2:
            raise ValueError(f"train.sequence_length must be at least 2 transitions, got {self.sequence_length}")
        if not 0 <= self.sequence_warmup < self.sequence_length:
            raise ValueError(f"train.sequence_warmup must be in [0, train.sequence_length): the first steps of a "
                             f"sequence without loss, got {self.sequence_warmup}")  # fmt: skip
        if self.image_shift < 0:
            raise ValueError(f"train.image_shift must be 0 (off) or a number of pixels, got {self.image_shift}")
        if self.select_top_k < 0:
            raise ValueError(f"train.select_top_k must be 0 (off) or a number of checkpoints, got {self.select_top_k}")
        if self.select_top_k:
            require_positive_int(self.select_episodes, "train.select_episodes")
        if self.stall_limit < 0:
            raise ValueError(f"train.stall_limit must be 0 (off) or a number of steps, got {self.stall_limit}")
        if self.max_minutes is not None and not self.max_minutes > 0:
            raise ValueError(f"train.max_minutes must be positive or null, got {self.max_minutes!r}")
        if not 0 < self.gamma < 1:
            raise ValueError(f"train.gamma must be in (0, 1), got {self.gamma!r}")
        for name in ("priority_alpha", "priority_beta"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"train.{name} must be in [0, 1], got {getattr(self, name)!r}")
        if self.buffer_size < self.batch_size:
            raise ValueError(f"train.buffer_size ({self.buffer_size}) must be at least train.batch_size "
                             f"({self.batch_size})")  # fmt: skip
        if self.learning_starts < self.batch_size:
            raise ValueError(f"train.learning_starts ({self.learning_starts}) must be at least train.batch_size")
        if not 0 <= self.eps_end <= self.eps_init <= 1:
            raise ValueError(f"need 0 <= train.eps_end <= train.eps_init <= 1, got {self.eps_end}, {self.eps_init}")
        if self.frames_per_batch % self.num_workers:
            raise ValueError(f"train.frames_per_batch ({self.frames_per_batch}) must divide by train.num_workers")
        require_choices([self.loss], ["l2", "smooth_l1", "l1"], "train.loss")
        require_choices([self.replay_images], ["uint8", "float32"], "train.replay_images")
        require_choices([self.target_update], ["hard", "soft"], "train.target_update")
        require_choices([self.logger], ["csv", "tensorboard"], "train.logger")
        require_choices([self.collector], COLLECTORS, "train.collector")
        if self.logger == "tensorboard" and importlib.util.find_spec("tensorboard") is None:
            raise ValueError("train.logger=tensorboard needs the tensorboard package: pip install tensorboard")
        if self.collector == "ray":
            self._check_ray()
        if self.demos.frames:
            self._check_demos()
        if require_number(self.teacher_labels.weight, "train.teacher_labels.weight") < 0:
            raise ValueError(f"train.teacher_labels.weight must be >= 0 (0: off), got {self.teacher_labels.weight!r}")
        if self.teacher_labels.weight:
            _above_zero(self.teacher_labels, "train.teacher_labels", "margin")
        if self.teacher_labels.anneal_frames < 0:  # an int: the schema's type
            raise ValueError("train.teacher_labels.anneal_frames must be >= 0 (0: a constant weight), got "
                             f"{self.teacher_labels.anneal_frames!r}")  # fmt: skip
        if require_number(self.teacher_labels.forward_tolerance_m, "train.teacher_labels.forward_tolerance_m") < 0:
            raise ValueError("train.teacher_labels.forward_tolerance_m must be >= 0 (0: the exact best heading), got "
                             f"{self.teacher_labels.forward_tolerance_m!r}")  # fmt: skip
        if require_number(self.td_weight, "train.td_weight") < 0:
            raise ValueError(f"train.td_weight must be >= 0, got {self.td_weight!r}")
        if not self.td_weight and not (self.teacher_labels.weight and not self.teacher_labels.anneal_frames):
            raise ValueError("train.td_weight=0 trains on the teacher's labels alone: it needs a constant "
                             "train.teacher_labels.weight > 0 (and train.teacher_labels.anneal_frames=0)")  # fmt: skip
        if not self.td_weight and (self.prioritized_replay or self.demos.frames):
            raise ValueError("train.td_weight=0 leaves no TD error to prioritise by and no TD loss on the "
                             "demonstrations: set train.prioritized_replay=false and train.demos.frames=0")  # fmt: skip

    def _check_demos(self) -> None:
        from abn_torchrl.data.demonstrations import TEACHERS

        d = self.demos
        require_positive_int(d.frames, "train.demos.frames")
        require_choices([d.teacher], TEACHERS, "train.demos.teacher")
        if not 0 <= d.ratio < 1:
            raise ValueError(f"train.demos.ratio must be in [0, 1): the share of a batch from the demonstrations, "
                             f"got {d.ratio!r}")  # fmt: skip
        if d.ratio == 0 and not d.pretrain_updates > 0:
            raise ValueError("train.demos.ratio=0 uses the demonstrations for pre-training only; set "
                             "train.demos.pretrain_updates > 0")  # fmt: skip
        if d.ratio and not 1 <= round(self.batch_size * d.ratio) < self.batch_size:
            raise ValueError(f"train.demos.ratio ({d.ratio}) x train.batch_size ({self.batch_size}) must round to at "
                             "least one and fewer than all transitions of a batch")  # fmt: skip
        _above_zero(d, "train.demos", "margin")
        if require_number(d.weight, "train.demos.weight") < 0:
            raise ValueError(f"train.demos.weight must be >= 0, got {d.weight!r}")
        if d.pretrain_updates < 0:
            raise ValueError(f"train.demos.pretrain_updates must be >= 0, got {d.pretrain_updates!r}")
        if self.prioritized_replay:
            raise ValueError("train.demos with train.prioritized_replay: the priorities would cover the agent's "
                             "transitions only; use one of them")  # fmt: skip

    def _check_ray(self) -> None:
        """Every collector actor must fit on a Ray started here, or it would wait forever (on a cluster,
        ``address``, the actors' CPUs must be free within ``start_timeout_s``: checked at start-up)."""
        if importlib.util.find_spec("ray") is None:
            raise ValueError("train.collector=ray needs the ray package: pip install ray")
        _above_zero(self.ray, "train.ray", "cpus_per_worker start_timeout_s")
        if self.ray.address is None:
            cpus = self.ray.num_cpus if self.ray.num_cpus is not None else os.cpu_count()
            require_positive_int(cpus, "train.ray.num_cpus")
            if self.num_workers * self.ray.cpus_per_worker > cpus:
                raise ValueError(f"train.num_workers ({self.num_workers}) x train.ray.cpus_per_worker "
                                 f"({self.ray.cpus_per_worker}) exceeds the {cpus} CPUs of a local Ray "
                                 "(train.ray.num_cpus): the collector actors could never all start")  # fmt: skip


@dataclass
class ModelConfig:
    """``conf/model``: the NavQNetwork's widths."""

    channels: list[int] = MISSING
    subgoal_channels: int = MISSING
    hidden: int = MISSING
    recurrent_hidden: int = MISSING
    recurrent_skip: bool = MISSING
    dueling: bool = MISSING

    def __post_init__(self) -> None:
        _positive(self, "model", "subgoal_channels hidden")
        if self.recurrent_hidden < 0:
            raise ValueError(f"model.recurrent_hidden must be 0 (no GRU) or a number of units, "
                             f"got {self.recurrent_hidden}")  # fmt: skip
        if not self.channels:
            raise ValueError("model.channels must list at least one width")
        for width in self.channels:
            require_positive_int(width, "model.channels")


@dataclass
class DistillConfig:
    """``conf/distill``: the attention branch's distillation (docs/attention.md)."""

    frames: int = MISSING
    epsilon: float = MISSING
    val_fraction: float = MISSING
    epochs: int = MISSING
    milestones: list[int] = MISSING
    lr: float = MISSING
    momentum: float = MISSING
    weight_decay: float = MISSING
    temperature: float = MISSING
    batch_size: int = MISSING
    hidden: list[int] = MISSING
    map_variant: str = MISSING

    def __post_init__(self) -> None:
        from abn_torchrl.modules import MAP_VARIANTS

        _positive(self, "distill", "epochs batch_size")
        require_collected_frames(self.frames, "distill.frames")
        for width in self.hidden:
            require_positive_int(width, "distill.hidden")
        _above_zero(self, "distill", "lr momentum")
        for name in ("weight_decay", "temperature"):
            if getattr(self, name) < 0:
                raise ValueError(f"distill.{name} must be non-negative, got {getattr(self, name)!r}")
        _milestones(self.milestones, self.epochs, "distill.milestones", "distill.epochs")
        if not 0 < self.val_fraction < 1:
            raise ValueError(f"distill.val_fraction must be in (0, 1), got {self.val_fraction}")
        if not 0 <= self.epsilon <= 1:
            raise ValueError(f"distill.epsilon must be in [0, 1], got {self.epsilon}")
        require_choices([self.map_variant], MAP_VARIANTS, "distill.map_variant")


@dataclass
class MapsConfig:
    """``conf/maps``: the attention-map figures written after distillation."""

    sweep_images: int = MISSING
    sweep_distance_m: float = MISSING
    gif_max_steps: int = MISSING

    def __post_init__(self) -> None:
        _positive(self, "maps", "sweep_images gif_max_steps")
        _above_zero(self, "maps", "sweep_distance_m")


@dataclass
class SanityConfig:
    """``explain.sanity``: the randomisation test's retrained branch (checked by :class:`ExplainConfig`)."""

    states: int = MISSING
    draws: int = MISSING
    frames: int = MISSING
    epochs: int = MISSING
    milestones: list[int] = MISSING


@dataclass
class GroundTruthConfig:
    """``explain.ground_truth``: decisive clutter items (checked by :class:`ExplainConfig`)."""

    states: int = MISSING
    max_distance_m: float = MISSING
    min_pixels: int = MISSING
    max_per_episode: int = MISSING
    max_episodes: int = MISSING
    dilation: int = MISSING


@dataclass
class ExplainConfig:
    """``conf/explain``: explanation quality (``python -m abn_torchrl.explain``; docs/explain.md)."""

    states: int = MISSING
    max_states_per_episode: int = MISSING
    collected_frames: int = MISSING
    epsilon: float = MISSING
    methods: list[str] = MISSING
    step: int = MISSING
    temperature: float = MISSING
    bootstrap: int = MISSING
    examples: int = MISSING
    smoothgrad_samples: int = MISSING
    smoothgrad_noise: float = MISSING
    ig_steps: int = MISSING
    perturbation_sigma: float = MISSING
    perturbation_blur_sigma: float = MISSING
    perturbation_stride: int = MISSING
    sanity: SanityConfig = MISSING
    ground_truth: GroundTruthConfig = MISSING

    def __post_init__(self) -> None:
        from abn_torchrl.explain.quality import REFERENCE
        from abn_torchrl.explain.saliency import METHODS

        _positive(self, "explain", "states max_states_per_episode step bootstrap examples smoothgrad_samples "
                                   "ig_steps perturbation_stride")  # fmt: skip
        require_collected_frames(self.collected_frames, "explain.collected_frames")
        if self.states < 2:
            raise ValueError("explain.states must be at least 2 (the intervals resample states)")
        if self.collected_frames < self.states:
            raise ValueError(f"explain.collected_frames ({self.collected_frames}) must be at least explain.states "
                             f"({self.states})")  # fmt: skip
        require_choices(self.methods, METHODS, "explain.methods")
        if REFERENCE not in self.methods:
            raise ValueError(f"explain.methods must include {REFERENCE!r}, the map the baselines are compared with")
        _above_zero(self, "explain", "temperature smoothgrad_noise perturbation_sigma perturbation_blur_sigma")
        if not 0 <= self.epsilon <= 1:
            raise ValueError(f"explain.epsilon must be in [0, 1], got {self.epsilon}")
        g = self.ground_truth
        _positive(g, "explain.ground_truth", "states min_pixels max_per_episode max_episodes")
        if g.states < 2:
            raise ValueError("explain.ground_truth.states must be at least 2 (the intervals resample states)")
        if g.dilation < 0:
            raise ValueError(f"explain.ground_truth.dilation must be a number of pixels >= 0, got {g.dilation!r}")
        _above_zero(g, "explain.ground_truth", "max_distance_m")
        s = self.sanity
        _positive(s, "explain.sanity", "states draws epochs")
        require_collected_frames(s.frames, "explain.sanity.frames")
        _milestones(s.milestones, s.epochs, "explain.sanity.milestones", "explain.sanity.epochs")


@dataclass
class AugmentConfig:
    """``segnet.augment``: the paper's augmentations, each drawn per image (checked by :class:`SegNetConfig`)."""

    flip: float = MISSING
    crop: float = MISSING
    crop_min_scale: float = MISSING
    contrast: float = MISSING
    contrast_range: list[float] = MISSING
    noise: float = MISSING
    noise_std: float = MISSING


@dataclass
class SegNetConfig:
    """``conf/segnet``: the real proxy's SegNet and its training views (docs/sim_to_real.md)."""

    channels: list[int] = MISSING
    convs_per_stage: int = MISSING
    train_images: int = MISSING
    val_images: int = MISSING
    train_seed: int = MISSING
    val_seed: int = MISSING
    frame_stride: int = MISSING
    yaw_jitter_deg: float = MISSING
    epochs: int = MISSING
    batch_size: int = MISSING
    lr: float = MISSING
    weight_decay: float = MISSING
    track_val: bool = MISSING
    augment: AugmentConfig = MISSING
    grid_images: int = MISSING

    def __post_init__(self) -> None:
        _positive(self, "segnet", "convs_per_stage train_images val_images frame_stride epochs batch_size grid_images")
        if not self.channels:
            raise ValueError("segnet.channels must list at least one width")
        for width in self.channels:
            require_positive_int(width, "segnet.channels")
        _above_zero(self, "segnet", "lr")
        for name in ("weight_decay", "yaw_jitter_deg"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"segnet.{name} must be non-negative, got {getattr(self, name)!r}")
        a = self.augment
        for name in ("flip", "crop", "contrast", "noise"):
            if not 0 <= getattr(a, name) <= 1:
                raise ValueError(f"segnet.augment.{name} is a probability in [0, 1], got {getattr(a, name)!r}")
        if not 0 < a.crop_min_scale <= 1:
            raise ValueError(f"segnet.augment.crop_min_scale must be in (0, 1], got {a.crop_min_scale!r}")
        if len(a.contrast_range) != 2 or not 0 < a.contrast_range[0] <= a.contrast_range[1]:
            raise ValueError(f"segnet.augment.contrast_range must be [low, high] with 0 < low <= high, "
                             f"got {list(a.contrast_range)}")  # fmt: skip
        if a.noise_std < 0:
            raise ValueError(f"segnet.augment.noise_std must be non-negative, got {a.noise_std!r}")


@dataclass
class HomesConfig:
    """``conf/homes``: Table I's evaluation homes, each a non-empty list of loadable layouts."""

    seen: list[str] = MISSING
    unseen: list[str] = MISSING

    def __post_init__(self) -> None:
        from abn_torchrl.scene.homes import load_homes
        from abn_torchrl.scene.layout import LayoutError

        for name in ("seen", "unseen"):
            if not getattr(self, name):
                raise ValueError(f"homes.{name} must be a non-empty list of layout names")
            for layout in getattr(self, name):
                try:
                    load_homes(layout)
                except LayoutError as err:
                    raise ValueError(f"homes.{name}: {err}") from None


@dataclass
class RewardsSchema:
    """``env.rewards``: the types of :class:`~abn_torchrl.envs.core.Rewards` (which checks the values)."""

    goal: float = MISSING
    crash: float = MISSING
    dist_scale: float = MISSING
    step: float = MISSING
    progress: str = MISSING
    proximity: float = MISSING
    proximity_m: float = MISSING


@dataclass
class ClutterSchema:
    """``env.clutter``: the types of :class:`~abn_torchrl.envs.clutter.ClutterConfig` (which checks the values)."""

    min_count: int = MISSING
    max_count: int = MISSING
    blocking: int = MISSING
    kinds: list[str] = MISSING
    lateral_m: float = MISSING
    near_path_m: float = MISSING
    keep_clear_m: float = MISSING
    reach_margin_m: float = MISSING
    max_tries: int = MISSING
    walkers: int = MISSING
    walker_span_m: float = MISSING
    walker_speed_m: float = MISSING


@dataclass
class EnvSchema:
    """``conf/env``: the transform options of :func:`~abn_torchrl.envs.make_env` and the fields of
    :class:`~abn_torchrl.envs.core.HomeNavConfig` but ``sensors`` (from ``input`` and ``extra_sensors``).
    The env's own dataclasses are frozen, and OmegaConf makes a frozen node read-only (no overrides), so
    this is their mutable twin (``tests/test_schemas.py`` keeps the two in step);
    :func:`~abn_torchrl.envs.factory.split_env_config` checks the values."""

    input: str = MISSING
    semantic_encoding: str = MISSING
    subgoal_max_distance: float = MISSING
    max_depth: float = MISSING
    extra_sensors: list[str] = MISSING
    previous_action: Any = MISSING  # false, true or a number of past actions
    frame_stack: int = MISSING
    stall_meter: int = MISSING
    layout: list[str] = MISSING
    appearance: str = MISSING
    image_size: int = MISSING
    max_steps: int = MISSING
    robot_radius: float = MISSING
    collision_margin: float = MISSING
    robot_height: float = MISSING
    forward_step: float = MISSING
    turn_deg: float = MISSING
    camera_height: float = MISSING
    camera_pitch_deg: float = MISSING
    camera_fov_deg: float = MISSING
    subgoal_radius: float = MISSING
    goal_radius: float = MISSING
    planning_margin: float = MISSING
    min_goal_distance: float = MISSING
    subgoal_spacing: float = MISSING
    planner_iterations: int = MISSING
    planner_min_iterations: int = MISSING
    planner_time_limit: float = MISSING
    rewards: RewardsSchema = MISSING
    jitter_m: float = MISSING
    jitter_deg: float = MISSING
    swap_prob: float = MISSING
    plan_on_nominal_layout: bool = MISSING
    clutter: ClutterSchema = MISSING
    subgoal_track_radius: float = MISSING
    subgoal_lookahead: int = MISSING
    obstacle_memory: int = MISSING
    obstacle_memory_range: float = MISSING
    obstacle_memory_map: bool = MISSING
    replay_failed: float = MISSING

    def __post_init__(self) -> None:
        from abn_torchrl.envs.factory import split_env_config

        split_env_config(asdict(self))  # a ConfigError is a ValueError naming the key


GROUP_SCHEMAS = {
    "env": EnvSchema, "seeds": SeedsConfig, "train": TrainConfig, "model": ModelConfig, "distill": DistillConfig,
    "maps": MapsConfig, "explain": ExplainConfig, "segnet": SegNetConfig, "homes": HomesConfig,
}  # fmt: skip
for _group, _schema in GROUP_SCHEMAS.items():
    ConfigStore.instance().store(group=_group, name="schema", node=_schema)
