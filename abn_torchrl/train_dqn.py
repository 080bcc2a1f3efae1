"""``python -m abn_torchrl.train_dqn``: DQN on the home navigation env with torchrl collectors.

Collect with epsilon-greedy -> store in the replay buffer -> sample -> DQNLoss -> optimiser and
target update -> push weights to the workers; evaluate greedily on held-out episodes and
checkpoint every N frames. ``resume=PATH`` (a checkpoint or run folder), or re-running in a run
folder that has a checkpoint with the same config (up to ``RESUMABLE_KEYS``), continues where it stopped.
A collector worker that dies ends the run with
a checkpoint and one error line. ``main`` returns the final evaluation success rate, the objective of
an Optuna sweep (``+sweep=optuna_dqn``).
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import hydra
import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from tensordict import TensorDictBase
from tensordict.nn import TensorDictSequential
from torchrl.data import Categorical, LazyTensorStorage, TensorDictReplayBuffer
from torchrl.envs import RewardSum
from torchrl.modules import EGreedyModule, set_recurrent_mode
from torchrl.objectives import DQNLoss, HardUpdate, SoftUpdate
from torchrl.record.loggers import get_logger
from tqdm import tqdm

from abn_torchrl.agents import (
    TRAINING_ONLY_ENV,
    build_network,
    learning_config,
    load_dqn,
    stored_config,
)
from abn_torchrl.app import run_app
from abn_torchrl.atomic import copy_atomic, write_text_atomic
from abn_torchrl.checkpoint import CheckpointError, load_checkpoint, load_state, save_checkpoint
from abn_torchrl.collectors import CollectorError, collect, make_collector, sync_weights
from abn_torchrl.config import CONF_DIR, ConfigError
from abn_torchrl.data import (
    LOSS_MASK_KEY,
    ProportionalSampler,
    as_sequences,
    demonstrations,
    load_replay,
    replay_dir,
    save_replay,
    shift_images,
)
from abn_torchrl.envs import ACTION_NAMES, GeodesicTeacher, make_env
from abn_torchrl.envs.evaluation import run_trials, summarize
from abn_torchrl.modules import (
    IMAGE_KEY,
    RECURRENT_STATE_KEY,
    REPLAYED_HIDDEN_OUT_KEY,
    SUBGOAL_KEY,
    carry_recurrent_state,
    make_q_actor,
    recurrent_state_transforms,
)
from abn_torchrl.objectives import LargeMarginLoss
from abn_torchrl.record import plot_learning_curves, read_csv_scalars, trim_csv_scalars
from abn_torchrl.transforms import StallTermination, TeacherLabel, WorkerMultiStep, ended_by_stall, split_streams
from abn_torchrl.transforms.multistep import TRAJ_KEY

STORED_KEYS = [IMAGE_KEY, SUBGOAL_KEY, "action"]
STORED_NEXT_KEYS = [IMAGE_KEY, SUBGOAL_KEY, "reward", "done", "terminated"]
RECURRENT_KEYS = [RECURRENT_STATE_KEY, "is_init", ("next", RECURRENT_STATE_KEY)]  # also stored for a recurrent network
IMAGE_KEYS = [IMAGE_KEY, ("next", IMAGE_KEY)]  # [0, 1] floats, stored as uint8 with train.replay_images=uint8
MULTISTEP_EXTRAS = ["gamma", "nonterminal", ("next", "original_reward")]  # written by MultiStepTransform, unused
EVAL_SCALARS = ["eval_success_rate", "eval_spl", "eval_collisions"]
CURVES = ["train_episode_return", "train_success_rate", "train_collision_rate", "train_stall_end_rate",
          "train_loss", "teacher_loss", "demo_agreement", "teacher_agreement", "epsilon", "eval_success_rate",
          "eval_spl"]  # fmt: skip
# logged scalar: key of Learner.update's result
SCALARS_OF_UPDATE = {"train_loss": "loss", "teacher_loss": "loss_teacher", "demo_agreement": "demo_agreement",
                     "teacher_agreement": "teacher_agreement"}  # fmt: skip
TEACHER_KEY = "teacher_action"  # the geodesic teacher's action, with train.teacher_labels
SELECTION_SEED_OFFSET = 500_000  # the final selection's episodes: eval_seed + this + i, apart from the periodic ones


def validate(cfg: DictConfig) -> None:
    """What the schemas cannot check alone: the training look, and seeds against frames."""
    if cfg.env.get("appearance", "sim") != "sim":
        raise ConfigError(f"env.appearance: DQNs train in the sim look; {cfg.env.appearance!r} is held out for the "
                          "real proxy (python -m abn_torchrl.evaluate)")  # fmt: skip
    t = cfg.train
    for key in ("seed", "eval_seed"):
        if isinstance(cfg[key], bool) or not isinstance(cfg[key], int):
            raise ConfigError(f"{key} must be an integer, got {cfg[key]!r}")
    if cfg.seed < 0 or cfg.seed + t.frames + t.num_workers > cfg.eval_seed:
        raise ConfigError(f"seed ({cfg.seed}) must be in [0, eval_seed - train.frames - train.num_workers]: "
                          f"training episode seeds (seed + frames done + worker) stay below eval_seed "
                          f"({cfg.eval_seed})")  # fmt: skip
    selection = SELECTION_SEED_OFFSET + t.select_episodes if t.select_top_k else 0
    last_eval_seed = cfg.eval_seed + max(t.eval_episodes, selection)
    if last_eval_seed > cfg.seeds.navigation:
        raise ConfigError(f"eval_seed ({cfg.eval_seed}): the periodic evaluation and the final selection run episodes "
                          f"up to {last_eval_seed}, into seeds.navigation ({cfg.seeds.navigation})")  # fmt: skip
    if 2 * t.image_shift >= cfg.env.image_size:
        raise ConfigError(f"train.image_shift ({t.image_shift}) must be below half of env.image_size "
                          f"({cfg.env.image_size}): a shift moves the image by up to that many pixels")  # fmt: skip
    if cfg.model.recurrent_hidden or t.sequence_replay:
        check_sequences(t)
    if t.init_from:
        if cfg.get("resume"):
            raise ConfigError(f"train.init_from ({t.init_from}) starts a new run from another run's network; resume= "
                              f"({cfg.resume}) continues a run with its own: give one of them")  # fmt: skip
        initial_weights(cfg)


def initial_weights(cfg: DictConfig) -> dict:
    """The network and target network stored in ``train.init_from``, checked to fit this config's network."""
    path = cfg.train.init_from
    try:
        stored = load_checkpoint(path, "dqn")["loss"]
        load_state(DQNLoss(make_q_actor(build_network(cfg)), delay_value=True, action_space="categorical"), stored,
                   "network", path)  # fmt: skip
    except CheckpointError as err:
        raise ConfigError(f"train.init_from: {err}") from None
    return stored


def check_sequences(t: DictConfig) -> None:
    """A recurrent network (or ``train.sequence_replay``) replays whole sequences of one worker's consecutive steps,
    through DQNLoss alone."""
    if t.batch_size % t.sequence_length:
        raise ConfigError(f"train.batch_size ({t.batch_size}) must be a multiple of train.sequence_length "
                          f"({t.sequence_length}): batches of replayed sequences are whole sequences")  # fmt: skip
    if t.frames_per_batch // t.num_workers < t.sequence_length:
        raise ConfigError(f"train.frames_per_batch / train.num_workers ({t.frames_per_batch // t.num_workers}) must "
                          f"be at least train.sequence_length ({t.sequence_length}): sequences are cut from each "
                          "worker's batches")  # fmt: skip
    for key, on in (("prioritized_replay", t.prioritized_replay), ("demos.frames", t.demos.frames),
                    ("teacher_labels.weight", t.teacher_labels.weight)):  # fmt: skip
        if on:
            raise ConfigError(f"train.{key}: not implemented for replayed sequences (model.recurrent_hidden > 0 or "
                              "train.sequence_replay); they train on the TD loss alone")  # fmt: skip


def make_training_env(env_cfg: dict, torch_threads: int = 1, stall_limit: int = 0, stall_penalty: float = 0.0,
                       teacher_labels: bool = False, seed: int | None = None,
                       forward_tolerance_m: float = 0.0, recurrent_state: tuple = ()):  # fmt: skip
    """The collector's env: ``make_env``, a recurrent policy's ``recurrent_state`` transforms
    (:func:`~abn_torchrl.modules.recurrent_state_transforms`), the stall termination (``train.stall_limit`` > 0), the
    geodesic teacher's labels (``train.teacher_labels``, driving on within ``forward_tolerance_m``) and an
    episode-return counter. Runs in each worker, so it also sets that process's torch threads (the policy
    forward there must not oversubscribe)."""
    torch.set_num_threads(torch_threads)
    env = make_env(env_cfg, seed=seed)
    for transform in recurrent_state:
        env.append_transform(transform.clone())
    if stall_limit:
        env.append_transform(StallTermination(stall_limit, stall_penalty))
    if teacher_labels:
        teacher = partial(GeodesicTeacher, forward_tolerance_m=forward_tolerance_m)
        env.append_transform(TeacherLabel(teacher, out_key=TEACHER_KEY))
    env.append_transform(RewardSum())
    return env


def resolve_resume(cfg: DictConfig, run_dir: Path) -> Path | None:
    if cfg.resume:
        return Path(cfg.resume)
    own = run_dir / "checkpoints" / "dqn.pt"
    return own if own.is_file() else None


def check_same_run(cfg: DictConfig, stored: dict, checkpoint: Path) -> None:
    """Refuse to continue the run folder's own checkpoint under another config.

    A re-run in a folder that holds ``checkpoints/dqn.pt`` resumes it implicitly; that is only right
    for the same run (a killed or requeued job). A new config in an old folder (e.g. an Optuna trial
    whose job number restarted at 0 in a fixed ``hydra.sweep.dir``) would otherwise take over another
    run's weights, optimiser and results. ``TRAINING_KEYS`` are compared, except ``RESUMABLE_KEYS``.
    """
    old, new = learning_config(stored), learning_config(OmegaConf.to_container(cfg, resolve=True))
    differ = sorted(k for k in old.keys() | new.keys() if old.get(k, "<unset>") != new.get(k, "<unset>"))
    if differ:
        shown = ", ".join(f"{k} ({old.get(k, '<unset>')!r} -> {new.get(k, '<unset>')!r})" for k in differ[:6])
        more = f" and {len(differ) - 6} more" if len(differ) > 6 else ""
        raise ConfigError(f"{checkpoint} belongs to a run with another config: {shown}{more}. Re-run with that "
                          "config to continue it, use a new run folder (hydra.run.dir / hydra.sweep.dir), or pass "
                          f"resume={checkpoint} to start from it on purpose")  # fmt: skip


RECENT_EPISODES = 100  # the training curves' window: the outcomes and returns of this many last episodes


def recent_episodes() -> dict[str, deque]:
    return {key: deque(maxlen=RECENT_EPISODES) for key in ("success", "collision", "stall_end", "return")}


@dataclass
class TrainState:
    """What a run has done besides its modules' weights: frames, optimiser steps, training wall time,
    the best periodic evaluation so far and the last one (with the frame count it ran at), the kept
    candidate checkpoints (``train.select_top_k``), the final selection among them, and the last episodes'
    outcomes (``recent``), so that a resumed run's training curves go on from the same window."""

    frames: int = 0
    updates: int = 0
    wall_time_s: float = 0.0
    best: dict = field(default_factory=lambda: {"success_rate": -1.0, "frames": 0})
    eval: dict = field(default_factory=dict)
    evaluated_at: int | None = None
    candidates: list = field(default_factory=list)
    selection: dict = field(default_factory=dict)
    recent: dict[str, deque] = field(default_factory=recent_episodes)

    def state_dict(self) -> dict:
        return dataclasses.asdict(self) | {"recent": {key: list(values) for key, values in self.recent.items()}}

    def load_state_dict(self, state: Mapping) -> None:
        defaults = TrainState()
        for f in dataclasses.fields(self):
            setattr(self, f.name, state.get(f.name, getattr(defaults, f.name)))
        self.recent = recent_episodes()  # a checkpoint from before the window was stored starts it empty
        for key, values in state.get("recent", {}).items():
            self.recent[key].extend(values)


def pack_images(transitions: TensorDictBase) -> TensorDictBase:
    """The [0, 1] images of ``transitions`` as uint8 (x 255, rounded): a quarter of float32's memory."""
    for key in IMAGE_KEYS:
        transitions.set(key, transitions.get(key).mul(255).round_().to(torch.uint8))
    return transitions


def unpack_images(transitions: TensorDictBase) -> TensorDictBase:
    """The inverse of :func:`pack_images`: float32 images in [0, 1]."""
    for key in IMAGE_KEYS:
        transitions.set(key, transitions.get(key).to(torch.float32).div_(255))
    return transitions


class Learner:
    """The DQN's torchrl pieces: Q-value actor, epsilon-greedy exploration, ``DQNLoss`` with its
    target updater, Adam, and the replay buffer fed with n-step transitions per worker stream (images
    stored as uint8 unless ``train.replay_images=float32``). With ``train.demos.frames`` (DQfD) a second
    buffer holds the teacher's n-step transitions: every replayed batch draws ``train.demos.ratio`` of its
    transitions from it (0: none; they serve the pre-training only), and those also get the large-margin loss
    on the teacher's actions. A recurrent network (``model.recurrent_hidden``) stores and replays sequences of
    ``train.sequence_length`` transitions (:func:`~abn_torchrl.data.as_sequences`) and takes the loss over
    their time dim, without their warm-up steps; ``train.sequence_replay`` does the same for a one-frame network.
    ``train.image_shift`` shifts every replayed image by a few random pixels (DrQ)."""

    def __init__(self, cfg: DictConfig) -> None:
        t = cfg.train
        network = build_network(cfg)
        self.actor, self.recurrent = make_q_actor(network), bool(cfg.model.recurrent_hidden)
        self.egreedy = EGreedyModule(Categorical(len(ACTION_NAMES)), eps_init=t.eps_init, eps_end=t.eps_end,
                                     annealing_num_steps=t.eps_frames)  # fmt: skip
        self.explore = TensorDictSequential(self.actor, self.egreedy)
        # a recurrent network's loss: the same modules, the GRU's state out of the replayed "next" (make_q_actor)
        valued = make_q_actor(network, hidden_out_key=REPLAYED_HIDDEN_OUT_KEY) if self.recurrent else self.actor
        self.loss = DQNLoss(valued, loss_function=t.loss, delay_value=True, double_dqn=t.double_dqn,
                            action_space="categorical")  # fmt: skip
        self.loss.make_value_estimator(gamma=t.gamma)
        self.sequence = (t.sequence_length, t.sequence_warmup) if self.recurrent or t.sequence_replay else None
        if self.sequence:
            self.loss.loss_mask_key = LOSS_MASK_KEY
        if t.target_update == "hard":
            self.target = HardUpdate(self.loss, value_network_update_interval=t.target_update_interval)
        else:
            self.target = SoftUpdate(self.loss, tau=t.soft_update_tau)
        self.optimizer = torch.optim.Adam(self.loss.parameters(), lr=t.lr)
        self.per_item = per_item = self.sequence[0] if self.sequence else 1  # transitions per stored item
        storage = LazyTensorStorage(t.buffer_size // per_item)
        self.prioritized = t.prioritized_replay
        sampler = ProportionalSampler(t.buffer_size, t.priority_alpha, t.priority_beta) if self.prioritized else None
        self.batch_size, self.demo_share = t.batch_size, round(t.batch_size * t.demos.ratio) if t.demos.frames else 0
        self.buffer = TensorDictReplayBuffer(storage=storage, sampler=sampler,
                                             batch_size=(t.batch_size - self.demo_share) // per_item)  # fmt: skip
        self.multistep = WorkerMultiStep(t.n_steps, t.gamma)  # n-step returns per worker stream (1: one-step TD)
        self.grad_clip, self.td_weight = t.grad_clip, t.td_weight
        self.compact, self.image_shift = t.replay_images == "uint8", t.image_shift
        self.demos = None
        if t.demos.frames:
            self.demos = TensorDictReplayBuffer(storage=LazyTensorStorage(t.demos.frames))
            self.demo_multistep = WorkerMultiStep(t.n_steps, t.gamma)
            self.margin, self.margin_weight = LargeMarginLoss(self.actor, t.demos.margin), t.demos.weight
        self.stored_keys, self.teacher = STORED_KEYS + RECURRENT_KEYS * self.recurrent, None
        if t.teacher_labels.weight:
            self.stored_keys = [*STORED_KEYS, TEACHER_KEY]
            self.teacher = LargeMarginLoss(self.actor, t.teacher_labels.margin)
            self.teacher.set_keys(action=TEACHER_KEY)
            self.teacher_labels = t.teacher_labels

    @property
    def stored_transitions(self) -> int:
        """Transitions in the replay buffer (a recurrent network's holds sequences of them)."""
        return len(self.buffer) * self.per_item

    def teacher_weight(self, frames: int) -> float:
        """The labels' weight after ``frames`` collected frames: ``train.teacher_labels.weight``, falling
        linearly to 0 at ``anneal_frames`` when that is set (kickstarting's schedule)."""
        labels = self.teacher_labels
        return labels.weight * (max(0.0, 1.0 - frames / labels.anneal_frames) if labels.anneal_frames else 1.0)

    def store(self, batch: TensorDictBase, demonstration: bool = False) -> None:
        """Add a collector batch to the replay buffer (``demonstration``: to the demonstrations' buffer) as
        (n-step) transitions."""
        buffer, multistep = (self.demos, self.demo_multistep) if demonstration else (self.buffer, self.multistep)
        kept = batch.select(*self.stored_keys, *[("next", key) for key in STORED_NEXT_KEYS], TRAJ_KEY)
        for stream in split_streams(kept):
            ready = multistep(stream)
            if ready is not None:
                transitions = ready.exclude("collector", *MULTISTEP_EXTRAS)
                if self.sequence is not None:
                    transitions = as_sequences(transitions, *self.sequence)
                buffer.extend(pack_images(transitions) if self.compact else transitions)

    def sample(self, demonstrations_only: bool = False) -> tuple[TensorDictBase, int]:
        """A replayed batch and how many of its last transitions are demonstrations."""
        if demonstrations_only:
            return self.demos.sample(self.batch_size), self.batch_size
        if not self.demo_share:
            return self.buffer.sample(), 0
        return torch.cat([self.buffer.sample(), self.demos.sample(self.demo_share)]), self.demo_share

    def update(self, steps: int, demonstrations_only: bool = False, frames: int = 0) -> dict[str, float]:
        """``steps`` optimiser steps on replayed batches (``demonstrations_only``: DQfD's pre-training), each
        followed by the target update, after ``frames`` collected frames; the last step's losses (and agreement
        with the demonstrations and the teacher's labels)."""
        teacher_weight = self.teacher_weight(frames) if self.teacher is not None else 0.0
        for _ in range(steps):
            batch, n_demo = self.sample(demonstrations_only)
            batch = unpack_images(batch) if self.compact else batch
            batch = shift_images(batch, IMAGE_KEYS, self.image_shift)  # DrQ (0: unchanged)
            loss, logged = torch.zeros(()), {}
            if self.td_weight:  # 0: no TD loss, the labels alone train the network (pure DAgger)
                with set_recurrent_mode(self.recurrent):  # a recurrent network: over the sequences' time dim
                    loss_td = self.loss(batch)
                loss, logged = self.td_weight * loss_td["loss"], {"loss": loss_td["loss"].item()}
            if n_demo:  # a second forward of the demonstrations: DQNLoss keeps its Q-values to itself
                margin = self.margin(batch[-n_demo:])
                loss = loss + self.margin_weight * margin["loss_margin"]
                logged |= {key: margin[key].item() for key in ("loss_margin", "demo_agreement")}
            if teacher_weight:  # the teacher's action on every replayed state, the agent's own included
                labelled = self.teacher(batch)
                loss = loss + teacher_weight * labelled["loss_margin"]
                logged |= {"loss_teacher": labelled["loss_margin"].item(),
                           "teacher_agreement": labelled["demo_agreement"].item()}  # fmt: skip
            self.optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(self.loss.parameters(), self.grad_clip)
            self.optimizer.step()
            self.target.step()
            if self.prioritized:  # DQNLoss wrote the batch's squared TD errors
                self.buffer.update_priority(batch["index"], batch["td_error"])
        return logged

    def state_dict(self) -> dict:
        return {"loss": self.loss.state_dict(), "optimizer": self.optimizer.state_dict(),
                "egreedy": self.egreedy.state_dict()}  # fmt: skip

    def load_state_dict(self, state: Mapping, source: Path) -> None:
        load_state(self.loss, state["loss"], "network and target network", source)
        load_state(self.optimizer, state["optimizer"], "optimiser", source)
        load_state(self.egreedy, state["egreedy"], "exploration state", source)


def save_run(path: Path, learner: Learner, state: TrainState, cfg: DictConfig) -> None:
    """A resumable ``dqn`` checkpoint: the learner, the run state, torch's RNG and the whole config."""
    payload = {"kind": "dqn", **learner.state_dict(), **state.state_dict(), "torch_rng": torch.get_rng_state()}
    save_checkpoint(path, payload | {"config": OmegaConf.to_container(cfg, resolve=True)})


def checkpoint_run(checkpoints: Path, learner: Learner, state: TrainState, cfg: DictConfig) -> None:
    """The run's resumable ``dqn.pt``, with ``train.save_replay`` the replay buffer beside it (saved first: a kill
    between the two leaves a buffer that the checkpoint does not match, and a resume then starts empty)."""
    if cfg.train.save_replay and len(learner.buffer):  # torchrl cannot dump an empty storage (DQfD's pre-training)
        save_replay(learner.buffer, replay_dir(checkpoints / "dqn.pt"), state.frames)
    save_run(checkpoints / "dqn.pt", learner, state, cfg)


def restore(cfg: DictConfig, run_dir: Path, learner: Learner, state: TrainState) -> None:
    """Continue from ``resume`` or the run folder's own checkpoint, if there is one: weights, optimiser,
    exploration, run state, RNG and (``train.save_replay``) the replay buffer; the CSV curves are cut back to
    the checkpoint, and the source's ``best.pt`` is copied into a new run folder. A new run with
    ``train.init_from`` starts from that checkpoint's network weights alone."""
    resume = resolve_resume(cfg, run_dir)
    if resume is None:
        if cfg.train.init_from:
            load_state(learner.loss, initial_weights(cfg), "network", cfg.train.init_from)
            print(f"starting from the network of {cfg.train.init_from}")
        return
    stored = load_checkpoint(resume, "dqn")
    if not cfg.resume:
        check_same_run(cfg, OmegaConf.to_container(stored_config(stored)), resume)
    missing = [key for key in ("optimizer", "egreedy", "torch_rng") if key not in stored]
    if missing:
        raise CheckpointError(f"checkpoint {resume} cannot be resumed: it holds no {', '.join(missing)} "
                              "(an exported agent keeps only the networks)")  # fmt: skip
    learner.load_state_dict(stored, resume)
    state.load_state_dict(stored)
    if state.evaluated_at != state.frames:  # the last evaluation is only kept if it ran at the checkpoint
        state.eval, state.evaluated_at = {}, None
    torch.set_rng_state(stored["torch_rng"])
    if cfg.train.save_replay:
        print(load_replay(learner.buffer, replay_dir(resume), state.frames))
    trim_csv_scalars(run_dir / "logs", state.frames)  # drop what a killed run logged after its checkpoint,
    if state.evaluated_at != state.frames:  # and an evaluation at the checkpoint's frames that it missed
        trim_csv_scalars(run_dir / "logs", state.frames - 1, names=EVAL_SCALARS)
    print(f"resuming from {resume} at {state.frames} frames")
    source = Path(resume)
    source_best = source.parent / "best.pt" if source.is_file() else source / "checkpoints" / "best.pt"
    own_best = run_dir / "checkpoints" / "best.pt"
    if source_best.is_file() and not own_best.is_file():
        copy_atomic(source_best, own_best)


class PeriodicEvaluation:
    """Greedy trials on the fixed held-out seeds (``eval_seed + i``), logged at the run's frame count; a new
    best success rate is saved as ``best.pt``. With ``train.select_top_k`` the k best evaluated checkpoints
    are kept, and :meth:`select` re-evaluates them on fresh episodes: a few periodic episodes make the best
    of many evaluations a lucky draw more often than the best agent."""

    def __init__(self, cfg: DictConfig, env_cfg: dict, logger, checkpoints: Path, actor) -> None:
        # the env of ``actor`` and its candidates; crashes at the robot's own radius, as held-out trials do
        self.env = carry_recurrent_state(make_env(env_cfg | TRAINING_ONLY_ENV), actor)
        self.seeds = [cfg.eval_seed + i for i in range(cfg.train.eval_episodes)]
        self.cfg, self.logger = cfg, logger
        self.best_path, self.candidates_dir = checkpoints / "best.pt", checkpoints / "candidates"

    def __call__(self, learner: Learner, state: TrainState) -> None:
        with torch.no_grad():
            metrics = summarize(run_trials(self.env, learner.actor, self.seeds))
        for name in EVAL_SCALARS:
            self.logger.log_scalar(name, metrics[name.removeprefix("eval_")], step=state.frames)
        state.eval, state.evaluated_at = metrics, state.frames
        if metrics["success_rate"] > state.best["success_rate"]:
            state.best = {"success_rate": metrics["success_rate"], "frames": state.frames,
                          "wall_time_s": state.wall_time_s}  # fmt: skip
            save_run(self.best_path, learner, state, self.cfg)
        if self.cfg.train.select_top_k:
            self.keep_candidate(learner, state, metrics)

    def keep_candidate(self, learner: Learner, state: TrainState, metrics: dict) -> None:
        """Keep this evaluation's checkpoint if it ranks in the top ``select_top_k`` so far (success, then SPL)."""
        entry = {"frames": state.frames, "success_rate": metrics["success_rate"], "spl": metrics["spl"],
                 "path": str(self.candidates_dir / f"frames_{state.frames:09d}.pt")}  # fmt: skip
        ranked = sorted([*state.candidates, entry], key=lambda c: (c["success_rate"], c["spl"]), reverse=True)
        state.candidates = ranked[: self.cfg.train.select_top_k]
        if entry in state.candidates and state.best["frames"] == state.frames:  # just saved as best.pt
            copy_atomic(self.best_path, Path(entry["path"]))
        elif entry in state.candidates:
            save_run(Path(entry["path"]), learner, state, self.cfg)
        for dropped in ranked[self.cfg.train.select_top_k :]:
            Path(dropped["path"]).unlink(missing_ok=True)

    def select(self, learner: Learner, state: TrainState) -> None:
        """Re-evaluate the kept candidates (with ``train.select_last`` also the final weights, whatever their
        periodic score) on ``select_episodes`` fresh episodes (``eval_seed + 500000 + i``) and copy the best
        (success, then SPL) to ``best.pt``; ``state.selection`` records every candidate's scores."""
        n = self.cfg.train.select_episodes
        seeds = [self.cfg.eval_seed + SELECTION_SEED_OFFSET + i for i in range(n)]
        candidates = list(state.candidates)
        if self.cfg.train.select_last and all(c["frames"] != state.frames for c in candidates):
            final = {"frames": state.frames, "success_rate": state.eval["success_rate"], "spl": state.eval["spl"],
                     "path": str(self.candidates_dir / f"frames_{state.frames:09d}.pt")}  # fmt: skip
            save_run(Path(final["path"]), learner, state, self.cfg)
            candidates.append(final)
        scored = []
        for candidate in tqdm(candidates, desc=f"select best.pt on {n} episodes", unit="checkpoint"):
            actor, _ = load_dqn(candidate["path"])
            with torch.no_grad():
                metrics = summarize(run_trials(self.env, actor, seeds))
            scored.append(candidate | {"reevaluated": {key: metrics[key] for key in ("success_rate", "spl", "trials")}})
        chosen = max(scored, key=lambda c: (c["reevaluated"]["success_rate"], c["reevaluated"]["spl"]))
        copy_atomic(Path(chosen["path"]), self.best_path)
        state.selection = {"frames": state.frames, "episodes": n, "chosen_frames": chosen["frames"],
                           "candidates": scored}  # fmt: skip


def learn_from(batch: TensorDictBase, learner: Learner, state: TrainState, t: DictConfig, logger) -> float:
    """Store a collector batch, count its frames and finished episodes (``state.recent``: the last ones' outcomes
    and return), log them, and update once enough is stored; returns the seconds the update took."""
    learner.store(batch)
    batch = batch.reshape(-1)
    state.frames += batch.numel()
    learner.egreedy.step(batch.numel())
    done = batch["next", "done"].squeeze(-1)
    ended = batch["next"][done]
    recent = state.recent
    recent["success"].extend(ended["success"].squeeze(-1).tolist())
    recent["collision"].extend(ended["collision"].squeeze(-1).tolist())
    recent["stall_end"].extend(ended_by_stall(ended).squeeze(-1).tolist())
    recent["return"].extend(batch["next", "episode_reward"][done].squeeze(-1).tolist())
    if recent["success"] and done.any():
        logger.log_scalar("train_success_rate", float(np.mean(recent["success"])), step=state.frames)
        logger.log_scalar("train_collision_rate", float(np.mean(recent["collision"])), step=state.frames)
        if t.stall_limit:  # episodes the stall termination ended
            logger.log_scalar("train_stall_end_rate", float(np.mean(recent["stall_end"])), step=state.frames)
        logger.log_scalar("train_episode_return", float(np.mean(recent["return"])), step=state.frames)
    logger.log_scalar("epsilon", learner.egreedy.eps.item(), step=state.frames)
    if learner.stored_transitions < t.learning_starts:
        return 0.0
    started = time.perf_counter()
    logged = learner.update(t.updates_per_batch, frames=state.frames)
    # the TD loss (none with train.td_weight=0), the labels' loss and the greedy action's agreement with the
    # demonstrations' actions and with the teacher's labels on the replayed states
    for name, key in SCALARS_OF_UPDATE.items():
        if key in logged:
            logger.log_scalar(name, logged[key], step=state.frames)
    state.updates += t.updates_per_batch
    return time.perf_counter() - started


def prepare_demonstrations(cfg: DictConfig, env_fn: partial, learner: Learner, state: TrainState,
                           checkpoints: Path) -> None:  # fmt: skip
    """DQfD's demonstrations (``train.demos``): the teacher's ``frames`` transitions in the training env from
    ``seeds.demos``, collected once and kept in ``checkpoints/demonstrations/``; then, in a fresh run, the
    ``pretrain_updates`` optimiser steps on them alone, checkpointed at 0 frames so a resume skips both. Both
    count in the run's wall time."""
    d, directory, began = cfg.train.demos, checkpoints / "demonstrations", time.perf_counter()
    try:
        load_replay(learner.demos, directory, d.frames)  # the ones this run collected before, if any
    except CheckpointError as err:
        raise CheckpointError(f"cannot load the demonstrations in {directory} ({err.__cause__}); delete that folder "
                              "to drive them again") from err  # fmt: skip
    if len(learner.demos):
        print(f"demonstrations: {len(learner.demos)} transitions from {directory}")
    else:
        started, successes, episodes = time.perf_counter(), 0, 0
        per_batch = cfg.train.frames_per_batch
        batches = demonstrations(partial(env_fn, seed=cfg.seeds.demos), d.teacher, d.frames, per_batch)
        for batch in tqdm(batches, desc=f"{d.teacher} demonstrations", total=-(-d.frames // per_batch)):
            learner.store(batch, demonstration=True)
            done = batch["next", "done"].squeeze(-1)
            episodes, successes = episodes + int(done.sum()), successes + int(batch["next", "success"][done].sum())
        save_replay(learner.demos, directory, d.frames)
        print(f"demonstrations: {len(learner.demos)} transitions of the {d.teacher} ({successes}/{episodes} episodes "
              f"ended at the goal) in {time.perf_counter() - started:.0f} s, kept in {directory}")  # fmt: skip
    if state.frames or state.updates or not d.pretrain_updates:
        state.wall_time_s += time.perf_counter() - began
        return
    chunk = 100
    for done in tqdm(range(0, d.pretrain_updates, chunk), desc="pre-training on demonstrations", unit="x100 updates"):
        logged = learner.update(min(chunk, d.pretrain_updates - done), demonstrations_only=True)
    state.updates, state.wall_time_s = d.pretrain_updates, state.wall_time_s + time.perf_counter() - began
    print(f"pre-trained {d.pretrain_updates} updates: loss {logged['loss']:.3f}, margin {logged['loss_margin']:.3f}, "
          f"agreement with the {d.teacher} {logged['demo_agreement']:.2f} (last batch)")  # fmt: skip
    checkpoint_run(checkpoints, learner, state, cfg)


def show_progress(progress: tqdm, frames: int, learner: Learner, state: TrainState) -> None:
    progress.update(frames)
    progress.set_postfix(
        eps=f"{learner.egreedy.eps.item():.2f}",
        success=f"{np.mean(state.recent['success']):.2f}" if state.recent["success"] else "-",
        eval=f"{state.eval.get('success_rate', float('nan')):.2f}",
        fps=f"{state.frames / max(state.wall_time_s, 1e-9):.0f}",
    )


def train(cfg: DictConfig, run_dir: Path) -> dict:
    """Train (or resume) a DQN; returns the final summary written to ``train.json``."""
    torch.set_num_threads(cfg.train.torch_threads)
    torch.manual_seed(cfg.seed)
    t, checkpoints = cfg.train, run_dir / "checkpoints"
    env_cfg = OmegaConf.to_container(cfg.env, resolve=True)
    learner, state = Learner(cfg), TrainState()
    restore(cfg, run_dir, learner, state)
    if state.frames >= t.frames:
        print(f"already trained for {state.frames} frames (train.frames={t.frames})")
    logger = get_logger(t.logger, str(run_dir / "logs"), "dqn")
    evaluate = PeriodicEvaluation(cfg, env_cfg, logger, checkpoints, learner.actor)
    collector = None
    labels = t.teacher_labels
    env_fn = partial(make_training_env, env_cfg, t.torch_threads, t.stall_limit, t.stall_penalty, bool(labels.weight),
                     forward_tolerance_m=labels.forward_tolerance_m,
                     recurrent_state=tuple(recurrent_state_transforms(learner.actor)))  # fmt: skip
    if learner.demos is not None:
        prepare_demonstrations(cfg, env_fn, learner, state, checkpoints)
    if t.frames > state.frames:
        # worker i runs env seed (seed + frames done + i): a resumed run draws fresh training episodes
        seeds = [{"seed": cfg.seed + state.frames + i} for i in range(t.num_workers)]
        collector = make_collector(t.collector, env_fn, learner.explore, seeds, t.frames_per_batch,
                                   t.frames - state.frames, OmegaConf.to_container(t.ray, resolve=True))  # fmt: skip

    progress = tqdm(total=t.frames, initial=state.frames, desc="train_dqn", unit="frame", dynamic_ncols=True)
    next_eval = (state.frames // t.eval_every_frames + 1) * t.eval_every_frames
    next_checkpoint = (state.frames // t.checkpoint_every_frames + 1) * t.checkpoint_every_frames
    started = time.perf_counter() - state.wall_time_s
    timing = {"wait_s": 0.0, "update_s": 0.0}  # waiting for batches; optimiser steps (the rest: bookkeeping)
    mark = time.perf_counter()
    try:
        for batch in collect(collector) if collector is not None else []:
            timing["wait_s"] += time.perf_counter() - mark
            timing["update_s"] += learn_from(batch, learner, state, t, logger)
            sync_weights(collector)
            state.wall_time_s = time.perf_counter() - started
            if state.frames >= next_eval:
                evaluate(learner, state)
                next_eval += t.eval_every_frames
            if state.frames >= next_checkpoint:
                checkpoint_run(checkpoints, learner, state, cfg)
                next_checkpoint += t.checkpoint_every_frames
            if t.max_minutes is not None and state.wall_time_s >= 60 * t.max_minutes:
                print(f"train.max_minutes ({t.max_minutes}) reached at {state.frames} frames")
                break
            show_progress(progress, batch.numel(), learner, state)
            mark = time.perf_counter()
    except CollectorError as err:
        checkpoint_run(checkpoints, learner, state, cfg)
        raise CollectorError(f"{err} -- training stopped at {state.frames} frames with a checkpoint in {run_dir}; "
                             f"re-run with hydra.run.dir={run_dir} to continue") from err  # fmt: skip
    finally:
        progress.close()
        if collector is not None:
            collector.shutdown()
    if state.evaluated_at != state.frames:
        evaluate(learner, state)
    if t.select_top_k and state.candidates and state.selection.get("frames") != state.frames:
        evaluate.select(learner, state)
    checkpoint_run(checkpoints, learner, state, cfg)
    plot_learning_curves(read_csv_scalars(run_dir / "logs"), run_dir / "learning_curves.png", CURVES,
                         title=f"DQN, input {cfg.env.input}")  # fmt: skip
    summary = {"frames": state.frames, "updates": state.updates, "wall_time_s": state.wall_time_s,
               "eval": state.eval, "best": state.best, "selection": state.selection,
               "timing_since_start": timing,  # of this process: a resumed run counts from the resume
               "checkpoint": str(checkpoints / "dqn.pt"), "best_checkpoint": str(checkpoints / "best.pt")}  # fmt: skip
    write_text_atomic(run_dir / "train.json", json.dumps(summary, indent=2))
    return summary


@hydra.main(config_path=str(CONF_DIR), config_name="train_dqn", version_base="1.3")
def main(cfg: DictConfig) -> float:
    """Train; returns the final evaluation success rate (what ``hydra/sweeper=optuna`` maximises)."""
    summary, run_dir = run_app(cfg, validate, train)
    print(f"trained {summary['frames']} frames in {summary['wall_time_s']:.0f} s; "
          f"eval success {summary['eval']['successes']}/{summary['eval']['trials']}; run folder {run_dir}")  # fmt: skip
    return summary["eval"]["success_rate"]


if __name__ == "__main__":
    main()
