"""Trained agents from their checkpoints: the DQN, its attention branch and the SegNet, and the checks of
what a stored agent may run on (the episode seeds it trained on, the real proxy it can be evaluated in)."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import torch
from omegaconf import DictConfig, OmegaConf
from torchrl.objectives import DQNLoss

from abn_torchrl.checkpoint import CheckpointError, load_checkpoint, load_state
from abn_torchrl.config import ConfigError, flat_keys
from abn_torchrl.envs.factory import frame_stack, split_env_config, subgoal_scalars
from abn_torchrl.envs.real_proxy import require_held_out_look
from abn_torchrl.modules import AttentionBranch, NavQNetwork, QEnsemble, SegNet, make_q_actor
from abn_torchrl.transforms import INPUT_CHANNELS


def checked_load(key: str, load, *args):
    """``load(*args)``, a bad checkpoint becoming a :class:`ConfigError` naming the config ``key``."""
    try:
        return load(*args)
    except CheckpointError as err:
        raise ConfigError(f"{key}: {err}") from None


def build_network(cfg: DictConfig) -> NavQNetwork:
    """The Q-network for ``cfg.env.input`` and ``cfg.model``."""
    env_config, transform = split_env_config(cfg.env)
    return NavQNetwork(
        in_channels=INPUT_CHANNELS[transform["input"]] * frame_stack(transform),
        channels=tuple(cfg.model.channels),
        subgoal_channels=cfg.model.subgoal_channels,
        hidden=cfg.model.hidden,
        image_size=env_config.image_size,
        subgoal_scalars=subgoal_scalars(env_config, transform),
        dueling=cfg.model.dueling,
        recurrent_hidden=cfg.model.recurrent_hidden,
        recurrent_skip=cfg.model.recurrent_skip,
    )


# Options added after checkpoints were written, with the values that keep the behaviour those checkpoints had
# (``train.save_replay`` changes no behaviour: the default, so that a resumed old run saves its buffer from then on).
ADDED_OPTIONS = {
    "env": {"obstacle_memory": 0, "obstacle_memory_range": 2.0, "obstacle_memory_map": False, "stall_meter": 0,
            "subgoal_lookahead": 0, "frame_stack": 1, "collision_margin": 0.0, "replay_failed": 0.0,
            "rewards": {"progress": "euclidean", "proximity": 0.0, "proximity_m": 0.15},
            "clutter": {"walkers": 0, "walker_span_m": 1.6, "walker_speed_m": 0.1}},
    "model": {"dueling": False, "recurrent_hidden": 0, "recurrent_skip": False},
    "train": {"init_from": None, "prioritized_replay": False, "priority_alpha": 0.3, "priority_beta": 0.5,
              "stall_limit": 0, "stall_penalty": -15.0, "save_replay": True, "td_weight": 1.0,
              "select_last": False, "sequence_length": 16, "sequence_warmup": 4,
              "sequence_replay": False, "image_shift": 0,
              "demos": {"frames": 0, "teacher": "oracle", "ratio": 0.25, "margin": 0.8, "weight": 1.0,
                        "pretrain_updates": 0},
              "teacher_labels": {"weight": 0.0, "margin": 0.8, "anneal_frames": 0, "forward_tolerance_m": 0.0}},
}  # fmt: skip


# a training config's keys that say what its run learns; RESUMABLE_KEYS of them say how long and how (and where) it
# collects, not what it learns: a run continues under other values of those (train_dqn's resume check)
TRAINING_KEYS = ("seed", "eval_seed", "env", "model", "train")
RESUMABLE_KEYS = ("train.frames", "train.max_minutes", "train.num_workers", "train.collector", "train.ray",
                  "train.torch_threads", "train.eval_every_frames", "train.checkpoint_every_frames",
                  "train.select_episodes", "train.select_last", "train.save_replay")  # fmt: skip
SEED_KEYS = ("seed", "eval_seed")


def _under(key: str, prefixes: Sequence[str]) -> bool:
    return any(key == k or key.startswith(f"{k}.") for k in prefixes)


def learning_config(cfg: Mapping) -> dict[str, object]:
    """A training config's ``TRAINING_KEYS``, flat, without ``RESUMABLE_KEYS``: equal for two configs when a run of
    one may continue under the other."""
    training = flat_keys({key: cfg.get(key, "<unset>") for key in TRAINING_KEYS})
    return {key: value for key, value in training.items() if not _under(key, RESUMABLE_KEYS)}


def recipe_id(train_cfg: DictConfig) -> str:
    """A short id of what a stored run learned under but for its seeds and the length of its run: checkpoints with
    one id are seeds of one recipe (the training budget, ``train.frames``, counts as part of the recipe)."""
    cfg = OmegaConf.to_container(train_cfg, resolve=True)
    recipe = {key: value for key, value in learning_config(cfg).items() if not _under(key, SEED_KEYS)}
    recipe["train.frames"] = cfg.get("train", {}).get("frames")
    return hashlib.sha1(json.dumps(recipe, sort_keys=True, default=str).encode()).hexdigest()[:8]


def _set_defaults(node: DictConfig, defaults: dict) -> None:
    for key, value in defaults.items():
        if isinstance(value, dict) and key in node:
            _set_defaults(node[key], value)
        else:
            node.setdefault(key, value)


def stored_config(state: dict) -> DictConfig:
    """The training config stored in a ``dqn`` checkpoint, without the options removed since (``env.shader``:
    the renderer always uses the minimal shader) and with the options added since (:data:`ADDED_OPTIONS`)."""
    cfg = OmegaConf.create(state.get("config", {}))
    if "env" in cfg:
        cfg.env.pop("shader", None)
    for group, options in ADDED_OPTIONS.items():
        if group in cfg:
            _set_defaults(cfg[group], options)
    return cfg


def load_dqn_network(path: str | Path) -> tuple[NavQNetwork, DictConfig]:
    """The trained Q-network (eval mode) and the training config stored in a ``dqn`` checkpoint."""
    state = load_checkpoint(path, "dqn")
    cfg = stored_config(state)
    network = build_network(cfg)
    load_state(
        DQNLoss(make_q_actor(network), delay_value=True, action_space="categorical"), state["loss"], "network", path
    )
    return network.eval(), cfg


def load_one_frame_dqn(path: str | Path) -> tuple[NavQNetwork, DictConfig]:
    """:func:`load_dqn_network` for what explains one image's Q-values (the attention branch, its maps and
    scores): a recurrent DQN's Q-values also depend on its hidden state, so it is refused."""
    network, cfg = load_dqn_network(path)
    if network.recurrent_hidden:
        raise CheckpointError(f"{path} is a recurrent DQN (model.recurrent_hidden={network.recurrent_hidden}): the "
                              "attention branch explains one-frame networks; evaluate it with python -m "
                              "abn_torchrl.evaluate")  # fmt: skip
    return network, cfg


def load_dqn(path: str | Path) -> tuple[torch.nn.Module, DictConfig]:
    """The greedy Q-value actor and the training config stored in a ``dqn`` checkpoint."""
    network, cfg = load_dqn_network(path)
    return make_q_actor(network).eval(), cfg


# env keys that shape training alone, with the values a trained agent meets everywhere else: a training margin
# crashes steps before contact, while evaluation, distillation, explanation and the demo crash at the true radius;
# training may replay its failed episodes, the others draw theirs from the seeded stream alone
TRAINING_ONLY_ENV = {"collision_margin": 0.0, "replay_failed": 0.0}
# what the members of an ensemble may differ in: these shape training alone
ENSEMBLE_FREE_ENV_KEYS = ("rewards", *TRAINING_ONLY_ENV)


def deployed_env(train_cfg: DictConfig) -> dict:
    """The env config a checkpoint's agent acts in after training: its training env with
    :data:`TRAINING_ONLY_ENV` applied."""
    return OmegaConf.to_container(train_cfg.env, resolve=True) | TRAINING_ONLY_ENV


def load_dqn_ensemble(paths: Sequence[str | Path]) -> tuple[torch.nn.Module, list[DictConfig]]:
    """The greedy actor of a :class:`~abn_torchrl.modules.QEnsemble` of the ``dqn`` checkpoints at ``paths``, and
    their training configs. The members must have trained in one env config but for
    :data:`ENSEMBLE_FREE_ENV_KEYS`, so that they read the same observations; one that differs is refused, naming
    the key."""
    members, configs = zip(*(load_dqn_network(path) for path in paths), strict=True)
    for path, member in zip(paths, members, strict=True):
        if member.recurrent_hidden:
            raise CheckpointError(f"{path} is a recurrent DQN: an ensemble averages one-frame DQNs' Q-values")

    def observed(cfg: DictConfig) -> dict[str, object]:
        env = OmegaConf.to_container(cfg.env, resolve=True)
        return flat_keys({key: value for key, value in env.items() if key not in ENSEMBLE_FREE_ENV_KEYS})

    first = observed(configs[0])
    for path, cfg in zip(paths[1:], configs[1:], strict=True):
        other = observed(cfg)
        differing = sorted(key for key in first.keys() | other.keys() if first.get(key) != other.get(key))
        if differing:
            key = differing[0]
            theirs, ours = (config.get(key, "unset") for config in (other, first))
            raise CheckpointError(f"{path} cannot join an ensemble with {paths[0]}: env.{key} is {theirs!r} in the "
                                  f"former and {ours!r} in the latter (members may differ in "
                                  f"env.{', env.'.join(ENSEMBLE_FREE_ENV_KEYS)} alone)")  # fmt: skip
    return make_q_actor(QEnsemble(members)).eval(), list(configs)


def load_branch(path: str | Path, dqn: NavQNetwork) -> AttentionBranch:
    """The attention branch (eval mode) stored in an ``attention_branch`` checkpoint, for the feature map of ``dqn``."""
    state = load_checkpoint(path, "attention_branch")
    branch = AttentionBranch(dqn.feature_channels, n_actions=3, hidden=tuple(state["hidden"]))
    load_state(branch, state["branch"], "attention branch", path)
    return branch.eval()


def load_segnet(path: str | Path) -> tuple[SegNet, int]:
    """The trained SegNet (eval mode) stored in a ``segnet`` checkpoint, and the image side it was trained on."""
    state = load_checkpoint(path, "segnet")
    net = SegNet(
        n_classes=state["n_classes"], channels=tuple(state["channels"]), convs_per_stage=state["convs_per_stage"]
    )
    load_state(net, state["state"], "SegNet", path)
    return net.eval(), state["image_size"]


SEGNET_CAMERA_KEYS = ("camera_fov_deg", "camera_pitch_deg", "camera_height")  # beside the image size


def view_seeds(s: DictConfig | dict) -> dict[str, range]:
    """The episode seeds the SegNet's training and held-out views come from, given its ``segnet`` config:
    each episode gives at least one image, so they stay in ``[seed, seed + images)``."""
    return {"segnet.train_seed": range(s["train_seed"], s["train_seed"] + s["train_images"]),
            "segnet.val_seed": range(s["val_seed"], s["val_seed"] + s["val_images"])}  # fmt: skip


def load_segnet_views(path: str | Path) -> tuple[int, dict[str, float], dict[str, range]]:
    """What the SegNet checkpoint at ``path`` was trained on: the image side, the camera
    (:data:`SEGNET_CAMERA_KEYS`) and the :func:`view_seeds` (both empty for a checkpoint without its config)."""
    state = load_checkpoint(path, "segnet")
    config = state.get("config") or {}
    env = config.get("env", {})
    camera = {key: env[key] for key in SEGNET_CAMERA_KEYS if key in env}
    return state["image_size"], camera, view_seeds(config["segnet"]) if "segnet" in config else {}


def training_seeds(train_cfg: DictConfig, path: str | Path) -> dict[str, range]:
    """The episode seeds a DQN checkpoint's run trained on and picked its best agent on (its stored config):
    training episodes stay below ``eval_seed`` (``train_dqn.validate``), then come its evaluation episodes."""
    return {f"the training run of {path} (below its eval_seed + train.eval_episodes)":
            range(0, train_cfg.eval_seed + train_cfg.train.eval_episodes)}  # fmt: skip


def validate_real_proxy(real_proxy: DictConfig, agents: Mapping[str, DictConfig],
                        planned_segnet: tuple[int, dict[str, range]] | None = None) -> dict[str, range]:  # fmt: skip
    """The real-proxy checks of every app that runs agents there (evaluate, real_demo, pipeline):
    a held-out appearance, an env config each agent (``{name: its env config}``) runs under, and for the
    semantic agents a SegNet trained on images of their size and camera: the loadable ``real_proxy.segnet``,
    or ``planned_segnet`` (image size, view seeds) for one the caller has yet to train (with their env).
    Returns the episode seeds of the SegNet's views (``{what: seeds}``), which the agents' trials must avoid."""
    require_held_out_look(real_proxy.env.appearance)
    for env in agents.values():
        split_env_config(OmegaConf.merge(env, real_proxy.env))
    semantic = {name: env for name, env in agents.items() if env.input == "semantic"}
    if not semantic:
        return {}
    if planned_segnet is None:
        size, camera, views = checked_load("real_proxy.segnet", load_segnet_views, real_proxy.segnet)
        what, trained = "real_proxy.segnet", "was trained"
    else:
        (size, views), camera, what, trained = planned_segnet, {}, "the run's SegNet", "will train"
    for name, env in semantic.items():
        if env.image_size != size:
            raise ConfigError(f"{what} {trained} on {size} px images; {name} reads {env.image_size} px")
        for key, value in camera.items():
            if env.get(key) != value:
                raise ConfigError(f"{what} was trained on views with env.{key}={value}; {name} sees with "
                                  f"env.{key}={env.get(key)} (train a SegNet with that camera: python -m "
                                  f"abn_torchrl.train_segnet env.{key}={env.get(key)})")  # fmt: skip
    return {f"the views of {what} ({key})": seeds for key, seeds in views.items()}
