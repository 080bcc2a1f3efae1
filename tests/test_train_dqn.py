"""DQN training: smoke runs with 1 and 2 workers, checkpoints and resume, config validation, learning."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from omegaconf import OmegaConf
from torchrl.envs.utils import step_mdp
from torchrl.modules import set_recurrent_mode

from abn_torchrl.agents import TRAINING_KEYS, load_dqn, load_dqn_network, load_one_frame_dqn, stored_config
from abn_torchrl.app import check_config
from abn_torchrl.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from abn_torchrl.config import ConfigError
from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import run_trials, summarize
from abn_torchrl.evaluate import evaluate_policy
from abn_torchrl.explain.__main__ import validate as validate_explain
from abn_torchrl.export import describe_training
from abn_torchrl.modules import recurrent_state_transforms
from abn_torchrl.train_dqn import (
    Learner,
    PeriodicEvaluation,
    TrainState,
    make_training_env,
    train,
    unpack_images,
    validate,
)

TINY = [
    "env.layout=[living_room]", "env.image_size=16", "env.max_steps=40", "env.planner_min_iterations=200",
    "model.channels=[8,16,16]", "model.hidden=32", "train.frames_per_batch=32", "train.batch_size=16",
    "train.learning_starts=64", "train.eval_episodes=2", "train.eval_every_frames=100000",
    "train.checkpoint_every_frames=100000",
    "train.collector=multisync",  # in-process with one worker
]  # fmt: skip


def test_smoke_run_writes_a_loadable_checkpoint(compose_config, tmp_path):
    """In-process; a training with two spawned workers runs to its checkpoint in
    ``tests/test_faults.py``'s dead-worker test."""
    cfg = compose_config("train_dqn", [*TINY, "train.frames=192", "train.num_workers=1"])
    check_config(cfg, validate)
    summary = train(cfg, tmp_path)
    assert summary["frames"] == 192 and summary["updates"] > 0
    actor, saved_cfg = load_dqn(tmp_path / "checkpoints" / "dqn.pt")
    saved = load_checkpoint(tmp_path, "dqn")["loss"]
    trained = {k.removeprefix("value_network_params."): v for k, v in saved.items() if k.startswith("value_network_")}
    loaded = dict(actor.named_parameters())
    assert trained.keys() == loaded.keys()
    assert all(torch.equal(loaded[k], trained[k]) for k in trained)
    assert (tmp_path / "learning_curves.png").stat().st_size > 0
    assert (tmp_path / "train.json").is_file()
    env = make_env(dict(saved_cfg.env))
    td = actor(env.reset())
    assert td["action"].item() in (0, 1, 2)


@pytest.mark.parametrize(
    ("overrides", "channels", "scalars"),
    [
        (["env.input=blind"], 1, 2),
        (["env.previous_action=true"], 3, 5),
        (["env.previous_action=4", "env.stall_meter=32"], 3, 15),
        (["env.obstacle_memory=8", "model.dueling=true"], 3, 10),
        (["env.subgoal_lookahead=2"], 3, 6),
        (["train.collector=multiasync", "train.n_steps=3"], 3, 2),
        (["env.frame_stack=4", "train.replay_images=float32"], 12, 2),
    ],
)
def test_blind_memory_and_async_variants_train_and_load(compose_config, tmp_path, overrides, channels, scalars):
    cfg = compose_config("train_dqn", [*TINY, "train.frames=128", "train.num_workers=1", *overrides])
    check_config(cfg, validate)
    summary = train(cfg, tmp_path)
    assert summary["frames"] >= 128 and summary["updates"] > 0
    assert summary["timing_since_start"]["update_s"] > 0
    network, saved_cfg = load_dqn_network(tmp_path / "checkpoints" / "dqn.pt")
    assert network.trunk[0].in_channels == channels and network.subgoal_maps.conv.in_channels == scalars
    td = load_dqn(tmp_path / "checkpoints" / "dqn.pt")[0](make_env(dict(saved_cfg.env)).reset())
    assert td["image"].shape[0] == channels and td["subgoal_features"].shape == (scalars,)


def test_the_stall_termination_ends_random_training_episodes_and_their_outcomes_are_logged(compose_config, tmp_path):
    # epsilon 1: random actions, a third of them forward, stay within 0.5 m for 4 steps often
    cfg = compose_config("train_dqn", [*TINY, "train.frames=256", "train.num_workers=1", "train.eps_init=1",
                                       "train.eps_end=1", "train.stall_limit=4", "env.stall_meter=4"])  # fmt: skip
    check_config(cfg, validate)
    train(cfg, tmp_path)
    scalars = tmp_path / "logs" / "dqn" / "scalars"
    shares = {name: [float(line.split(",")[1]) for line in (scalars / f"{name}.csv").read_text().splitlines()]
              for name in ("train_stall_end_rate", "train_collision_rate", "train_success_rate")}  # fmt: skip
    assert max(shares["train_stall_end_rate"]) > 0
    last = [values[-1] for values in shares.values()]
    assert all(0 <= share <= 1 for share in last) and sum(last) <= 1 + 1e-6  # one outcome per episode at most
    untouched = tmp_path / "without"
    train(compose_config("train_dqn", [*TINY, "train.frames=64", "train.num_workers=1"]), untouched)
    assert not (untouched / "logs" / "dqn" / "scalars" / "train_stall_end_rate.csv").exists()


DEMOS = ["train.demos.frames=160", "train.demos.teacher=replanner", "train.demos.ratio=0.25",
         "train.demos.pretrain_updates=40"]  # fmt: skip


def test_dqfd_pretrains_on_the_teacher_then_mixes_its_transitions_into_every_batch(compose_config, tmp_path, capsys):
    cfg = compose_config("train_dqn", [*TINY, *DEMOS, "train.frames=128", "train.num_workers=1"])
    check_config(cfg, validate)
    summary = train(cfg, tmp_path)
    out = capsys.readouterr().out
    assert "demonstrations: " in out and "transitions of the replanner" in out and "pre-trained 40 updates" in out
    kept = json.loads((tmp_path / "checkpoints" / "demonstrations" / "abn_meta.json").read_text())
    assert kept == {"frames": 160, "transitions": 160}
    assert summary["updates"] == 40 + 2 * 3  # pre-training, then 2 per batch from learning_starts (64, 96, 128 frames)
    agreement = np.loadtxt(tmp_path / "logs" / "dqn" / "scalars" / "demo_agreement.csv", delimiter=",", ndmin=2)
    assert agreement[:, 0].tolist() == [64, 96, 128] and ((agreement[:, 1] >= 0) & (agreement[:, 1] <= 1)).all()

    resumed = compose_config("train_dqn", [*TINY, *DEMOS, "train.frames=160", "train.num_workers=1"])
    assert train(resumed, tmp_path)["updates"] == summary["updates"] + 2
    out = capsys.readouterr().out
    assert f"transitions from {tmp_path / 'checkpoints' / 'demonstrations'}" in out  # kept: not collected again
    assert "replanner" not in out and "pre-trained" not in out
    assert "DQfD: 160 replanner steps" in "\n".join(describe_training(load_checkpoint(tmp_path, "dqn")))
    shutil.rmtree(tmp_path / "checkpoints" / "demonstrations" / "storage")  # saved, then damaged
    with pytest.raises(CheckpointError, match="cannot load the demonstrations in .* delete that folder"):
        train(compose_config("train_dqn", [*TINY, *DEMOS, "train.frames=192", "train.num_workers=1"]), tmp_path)


def test_a_dqfd_batch_ends_in_its_share_of_demonstrations(compose_config):
    cfg = compose_config("train_dqn", [*TINY, *DEMOS, "train.n_steps=1"])
    learner = Learner(cfg)
    rollout = make_env(dict(cfg.env), seed=0).rollout(32, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(32, dtype=torch.long)
    learner.store(rollout.clone().set("action", torch.zeros(32, dtype=torch.long)).unsqueeze(0))
    learner.store(rollout.clone().set("action", torch.full((32,), 2)).unsqueeze(0), demonstration=True)
    batch, n_demo = learner.sample()
    assert n_demo == 4 and batch["action"].tolist() == [0] * 12 + [2] * 4  # 0.25 of 16 from the demonstrations
    batch, n_demo = learner.sample(demonstrations_only=True)
    assert n_demo == 16 and batch["action"].tolist() == [2] * 16
    assert set(learner.update(1)) == {"loss", "loss_margin", "demo_agreement"}
    cfg = compose_config("train_dqn", [*TINY, *DEMOS, "train.n_steps=1", "train.demos.ratio=0"])
    pretrain_only = Learner(cfg)
    pretrain_only.store(rollout.clone().set("action", torch.zeros(32, dtype=torch.long)).unsqueeze(0))
    pretrain_only.store(rollout.clone().set("action", torch.full((32,), 2)).unsqueeze(0), demonstration=True)
    batch, n_demo = pretrain_only.sample()
    assert n_demo == 0 and batch["action"].tolist() == [0] * 16  # ratio 0: the agent's transitions only
    assert pretrain_only.sample(demonstrations_only=True)[0]["action"].tolist() == [2] * 16
    assert set(pretrain_only.update(1)) == {"loss"}


def test_teacher_labels_reach_the_replay_and_the_loss_and_their_agreement_is_logged(compose_config, tmp_path):
    labels = ["train.teacher_labels.weight=1.0", "train.teacher_labels.margin=0.5"]
    cfg = compose_config("train_dqn", [*TINY, *labels, "train.frames=96", "train.num_workers=1"])
    check_config(cfg, validate)
    summary = train(cfg, tmp_path)
    assert summary["updates"] == 2 * 2  # at 64 and 96 frames
    agreement = np.loadtxt(tmp_path / "logs" / "dqn" / "scalars" / "teacher_agreement.csv", delimiter=",", ndmin=2)
    assert agreement[:, 0].tolist() == [64, 96] and ((agreement[:, 1] >= 0) & (agreement[:, 1] <= 1)).all()
    card = "\n".join(describe_training(load_checkpoint(tmp_path, "dqn")))
    assert "the geodesic teacher's action on every replayed state, large margin 0.5 x 1" in card

    learner = Learner(cfg)
    env = make_training_env(dict(cfg.env), teacher_labels=True, seed=0)
    rollout = env.rollout(32, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(32, dtype=torch.long)
    learner.store(rollout.unsqueeze(0))
    batch, _ = learner.sample()
    assert batch["teacher_action"].dtype == torch.int64 and set(batch["teacher_action"].tolist()) <= {0, 1, 2}
    logged = learner.update(1)
    assert set(logged) == {"loss", "loss_teacher", "teacher_agreement"} and logged["loss_teacher"] >= 0


def test_annealed_teacher_labels_fall_linearly_to_zero_and_then_leave_the_loss(compose_config):
    labels = ["train.teacher_labels.weight=2.0", "train.teacher_labels.anneal_frames=1000"]
    cfg = compose_config("train_dqn", [*TINY, *labels])
    check_config(cfg, validate)
    learner = Learner(cfg)
    assert [learner.teacher_weight(f) for f in (0, 250, 1000, 5000)] == [2.0, 1.5, 0.0, 0.0]
    env = make_training_env(dict(cfg.env), teacher_labels=True, seed=0)
    rollout = env.rollout(32, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(32, dtype=torch.long)
    learner.store(rollout.unsqueeze(0))
    assert "loss_teacher" in learner.update(1, frames=999) and set(learner.update(1, frames=1000)) == {"loss"}
    card = "\n".join(describe_training({"config": OmegaConf.to_container(cfg), "frames": 0, "updates": 0,
                                         "wall_time_s": 0.0}))  # fmt: skip
    assert "large margin 0.8 x 2, falling linearly to 0 at 1000 frames" in card


def test_without_the_td_loss_the_labels_alone_make_the_greedy_action_the_teachers(compose_config):
    dagger = ["train.teacher_labels.weight=1.0", "train.td_weight=0", "train.lr=3e-3",
              "train.teacher_labels.forward_tolerance_m=0.05"]  # fmt: skip
    cfg = compose_config("train_dqn", [*TINY, *dagger])
    check_config(cfg, validate)
    torch.manual_seed(0)  # the network's initialisation and the batches (seeds 0-7 all pass)
    learner = Learner(cfg)
    env = make_training_env(dict(cfg.env), teacher_labels=True, seed=0, forward_tolerance_m=0.05)
    rollout = env.rollout(32, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(32, dtype=torch.long)
    learner.store(rollout.unsqueeze(0))
    first = learner.update(1)
    assert set(first) == {"loss_teacher", "teacher_agreement"}  # no TD loss computed
    last = learner.update(150)
    assert last["loss_teacher"] < first["loss_teacher"] and last["teacher_agreement"] >= 0.9
    card = "\n".join(describe_training({"config": OmegaConf.to_container(cfg), "frames": 0, "updates": 0,
                                         "wall_time_s": 0.0}))  # fmt: skip
    assert "no TD loss (`train.td_weight=0`)" in card and "driving on within 0.05 m of the best heading" in card


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["train.td_weight=-1"], r"train\.td_weight must be >= 0"),
        (["train.teacher_labels.forward_tolerance_m=-0.1"], r"train\.teacher_labels\.forward_tolerance_m must be >= 0"),
        (["train.td_weight=0"], r"train\.td_weight=0 .* needs a constant train\.teacher_labels\.weight > 0"),
        (
            ["train.td_weight=0", "train.teacher_labels.weight=1", "train.teacher_labels.anneal_frames=10"],
            r"train\.td_weight=0 .* needs a constant",
        ),
        (
            ["train.td_weight=0", "train.teacher_labels.weight=1", "train.prioritized_replay=true"],
            r"train\.td_weight=0 leaves no TD error",
        ),
    ],
)
def test_bad_td_weights_fail_fast_naming_the_key(compose_config, overrides, message):
    with pytest.raises(ConfigError, match=message):
        check_config(compose_config("train_dqn", overrides), validate)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["train.teacher_labels.weight=-1"], r"train\.teacher_labels\.weight must be >= 0 \(0: off\)"),
        (
            ["train.teacher_labels.anneal_frames=-5"],
            r"train\.teacher_labels\.anneal_frames must be >= 0 \(0: a constant weight\)",
        ),
        (
            ["train.teacher_labels.weight=1", "train.teacher_labels.margin=0"],
            r"train\.teacher_labels\.margin must be positive",
        ),
        (["train.demos.ratio=1.0"], r"train\.demos\.ratio must be in \[0, 1\)"),
        (["train.demos.ratio=0"], r"train\.demos\.ratio=0 uses the demonstrations for pre-training only"),
        (["train.demos.ratio=0.005"], r"train\.demos\.ratio \(0\.005\) x train\.batch_size"),
        (["train.demos.margin=0"], r"train\.demos\.margin must be positive"),
        (["train.demos.weight=-1"], r"train\.demos\.weight must be >= 0"),
        (["train.demos.pretrain_updates=-5"], r"train\.demos\.pretrain_updates must be >= 0"),
        (["train.prioritized_replay=true"], r"train\.demos with train\.prioritized_replay"),
        (["train.demos.frames=-1"], r"train\.demos\.frames must be a positive integer"),
        (["train.demos.teacher=expert"], r"train\.demos\.teacher: unknown or empty \['expert'\]; choose from \["),
    ],
)
def test_bad_dqfd_and_teacher_label_configs_fail_fast_naming_the_key(compose_config, overrides, message):
    with pytest.raises(ConfigError, match=message):
        check_config(compose_config("train_dqn", ["train.demos.frames=1000", *overrides]), validate)


def test_max_minutes_stops_a_run_early_with_an_evaluated_checkpoint(compose_config, tmp_path):
    cfg = compose_config("train_dqn", [*TINY, "train.frames=100000", "train.num_workers=1", "train.max_minutes=0.001"])
    summary = train(cfg, tmp_path)
    assert 0 < summary["frames"] < 1000 and "success_rate" in summary["eval"]
    assert load_checkpoint(tmp_path, "dqn")["frames"] == summary["frames"]


def test_resume_continues_frames_optimiser_exploration_and_replay_buffer(compose_config, tmp_path, capsys):
    first = compose_config("train_dqn", [*TINY, "train.frames=128", "train.num_workers=1"])
    train(first, tmp_path)
    before = load_checkpoint(tmp_path, "dqn")
    replay = tmp_path / "checkpoints" / "replay_buffer" / "abn_meta.json"
    assert json.loads(replay.read_text()) == {"frames": 128, "transitions": 128}
    second = compose_config("train_dqn", [*TINY, "train.frames=256", "train.num_workers=1"])
    summary = train(second, tmp_path)  # same run folder: resumes from its checkpoint
    assert "replay buffer restored: 128 transitions" in capsys.readouterr().out
    assert json.loads(replay.read_text()) == {"frames": 256, "transitions": 256}  # the old ones kept, 128 added
    after = load_checkpoint(tmp_path, "dqn")
    assert before["frames"] == 128 and summary["frames"] == after["frames"] == 256
    assert after["updates"] > before["updates"]
    step_before = before["optimizer"]["state"][0]["step"].item()
    assert after["optimizer"]["state"][0]["step"].item() == step_before + (after["updates"] - before["updates"])
    assert after["egreedy"]["eps"] < before["egreedy"]["eps"]
    loss_csv = (tmp_path / "logs" / "dqn" / "scalars" / "train_loss.csv").read_text().splitlines()
    steps = [int(float(line.split(",")[0])) for line in loss_csv]
    assert min(steps) <= 128 < max(steps) == 256  # one curve across both runs
    # the curves' window of the last episodes goes on: the resumed run's first logged mean return counts the first
    # run's episodes too (a window started afresh would average the new episodes alone)
    ended, window = len(before["recent"]["return"]), after["recent"]["return"]
    assert ended >= 3 and window[:ended] == before["recent"]["return"] and len(window) > ended
    returns = np.loadtxt(tmp_path / "logs" / "dqn" / "scalars" / "train_episode_return.csv", delimiter=",", ndmin=2)
    first_resumed = returns[returns[:, 0] > 128][0, 1]
    means = {k: np.mean(window[: ended + k]) for k in range(1, len(window) - ended + 1)}
    counted = [k for k, mean in means.items() if first_resumed == pytest.approx(mean)]
    assert counted and first_resumed != pytest.approx(np.mean(window[ended : ended + counted[0]]))
    old_checkpoint = TrainState()
    old_checkpoint.load_state_dict({"frames": 64})  # a checkpoint from before the window was stored
    assert old_checkpoint.recent["success"].maxlen == 100 and not old_checkpoint.recent["success"]


def test_a_rerun_in_a_run_folder_with_another_config_is_refused(compose_config, tmp_path):
    train(compose_config("train_dqn", [*TINY, "train.frames=64", "train.num_workers=1"]), tmp_path)
    other = compose_config("train_dqn", [*TINY, "train.frames=64", "train.num_workers=1", "train.lr=1e-4",
                                         "train.eps_end=0.05"])  # fmt: skip
    with pytest.raises(ConfigError, match=r"another config: train\.eps_end \(0\.1 -> 0\.05\), train\.lr") as err:
        train(other, tmp_path)  # e.g. a new Optuna trial given an old trial's folder
    assert "resume=" in str(err.value)
    longer = compose_config("train_dqn", [*TINY, "train.frames=96", "train.num_workers=1",
                                          "train.checkpoint_every_frames=32"])  # fmt: skip
    assert train(longer, tmp_path)["frames"] == 96  # the same run, longer: resumes
    again = compose_config("train_dqn", [*TINY, "train.frames=96", "train.num_workers=1", "train.lr=1e-4",
                                         f"resume={tmp_path}"])  # fmt: skip
    assert train(again, tmp_path / "fine_tune")["frames"] == 96  # an explicit resume may change the config


def test_a_run_killed_after_its_final_checkpoint_is_not_evaluated_twice(compose_config, tmp_path):
    cfg = compose_config("train_dqn", [*TINY, "train.frames=64", "train.num_workers=1"])
    first = train(cfg, tmp_path)
    assert load_checkpoint(tmp_path, "dqn")["evaluated_at"] == 64  # the final checkpoint holds the evaluation
    (tmp_path / "train.json").unlink()  # the kill came between the final checkpoint and train.json
    second = train(cfg, tmp_path)
    assert second["eval"] == first["eval"] and second["frames"] == 64
    for name in ("eval_success_rate", "eval_spl", "eval_collisions"):
        rows = (tmp_path / "logs" / "dqn" / "scalars" / f"{name}.csv").read_text().splitlines()
        assert len(rows) == 1, rows

    state = load_checkpoint(tmp_path, "dqn")  # a kill after the final evaluation, before its checkpoint
    state["evaluated_at"] = None
    save_checkpoint(tmp_path / "checkpoints" / "dqn.pt", state)
    train(cfg, tmp_path)
    rows = (tmp_path / "logs" / "dqn" / "scalars" / "eval_success_rate.csv").read_text().splitlines()
    assert len(rows) == 1, rows  # the unrecorded evaluation's row is replaced, not repeated


def test_an_exported_agent_cannot_be_resumed_but_loads(compose_config, tmp_path):
    from abn_torchrl.export import export_agent

    run = tmp_path / "run"
    train(compose_config("train_dqn", [*TINY, "train.frames=64", "train.num_workers=1"]), run)
    evaluation = [{"column": column, "layouts": ["living_room"], "trials": 2, "successes": 1, "collisions": 1,
                   "clutter_collisions": 1, "mean_final_distance_m": 1.0, "spl": 0.25,
                   "camera_reliance": {"share": 0.5, "changed": 3, "states": 6}}
                  for column in ("seen", "unseen")]  # fmt: skip
    agent, card = export_agent(run, tmp_path / "agent.pt", evaluation, "python -m abn_torchrl.train_dqn ...")
    assert "optimizer" not in torch.load(agent, weights_only=True)
    text = card.read_text()
    assert "frames: 64" in text and "`semantic` (16 px, 60 deg camera), trained on layouts living_room" in text
    assert (
        "- unseen homes (living_room), 2 held-out trials: 1/2 successes, mean final distance 1.00 m, 1 "
        "collisions (1 with clutter), SPL 0.25, camera reliance 0.50 (3 of 6 states)"
    ) in text
    load_dqn(agent)
    again = compose_config("train_dqn", [*TINY, "train.frames=128", "train.num_workers=1", f"resume={agent}"])
    with pytest.raises(CheckpointError, match="cannot be resumed"):
        train(again, tmp_path / "resumed")


def test_init_from_starts_a_new_run_from_an_agents_network_alone(compose_config, tiny_dqn_run, tmp_path):
    """Fine-tuning on another task (here a longer episode limit) from an exported agent: its network, and its own
    frame count, optimiser and epsilon schedule."""
    source = load_checkpoint(tiny_dqn_run, "dqn")
    agent = save_checkpoint(tmp_path / "agent.pt", {key: source[key] for key in ("kind", "loss", "config")})
    common = [*TINY, "train.frames=64", "train.num_workers=1", "env.max_steps=60", "train.eps_init=0.5"]
    # learning_starts beyond the run's frames: no update, so the run ends with the weights it started from
    tuned = compose_config("train_dqn", [*common, "train.learning_starts=96", f"train.init_from={agent}"])
    check_config(tuned, validate)
    train(tuned, tmp_path / "tuned")
    after = load_checkpoint(tmp_path / "tuned", "dqn")
    assert after["frames"] == 64 and after["updates"] == 0 and not after["optimizer"]["state"]
    assert all(torch.equal(after["loss"][key], value) for key, value in source["loss"].items())
    train(compose_config("train_dqn", [*common, "train.learning_starts=96"]), tmp_path / "scratch")
    scratch = load_checkpoint(tmp_path / "scratch", "dqn")
    assert not all(torch.equal(scratch["loss"][key], value) for key, value in source["loss"].items())
    assert after["egreedy"]["eps"] == scratch["egreedy"]["eps"] < 0.5 < source["egreedy"]["eps"]  # its own schedule


def test_a_bad_init_from_fails_fast_naming_the_key(compose_config, tiny_dqn_run, tmp_path):
    run = ["train.frames=64", "train.num_workers=1"]
    with pytest.raises(ConfigError, match=r"train\.init_from: checkpoint .*missing\.pt does not exist"):
        check_config(compose_config("train_dqn", [*TINY, *run, f"train.init_from={tmp_path / 'missing.pt'}"]), validate)
    wider = [*TINY, *run, "model.hidden=64", f"train.init_from={tiny_dqn_run}"]
    with pytest.raises(ConfigError, match=r"train\.init_from: checkpoint .* the saved network does not fit this model"):
        check_config(compose_config("train_dqn", wider), validate)
    both = [*TINY, *run, f"train.init_from={tiny_dqn_run}", f"resume={tiny_dqn_run}"]
    with pytest.raises(ConfigError, match=r"train\.init_from .* give one of them"):
        check_config(compose_config("train_dqn", both), validate)


def test_corrupt_and_mismatched_checkpoints_give_clear_errors(compose_config, tmp_path):
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_dqn(bad)
    with pytest.raises(CheckpointError, match="does not exist"):
        load_dqn(tmp_path / "missing.pt")
    run = tmp_path / "run"
    train(compose_config("train_dqn", [*TINY, "train.frames=64", "train.num_workers=1"]), run)
    wider = compose_config("train_dqn", [*TINY, "train.frames=128", "train.num_workers=1", "model.hidden=64",
                                         f"resume={run}"])  # fmt: skip
    with pytest.raises(CheckpointError, match="does not fit this model"):
        train(wider, tmp_path / "other")


def test_loss_decreases_on_a_fixed_batch(compose_config):
    from torchrl.objectives import DQNLoss

    from abn_torchrl.agents import build_network
    from abn_torchrl.modules import make_q_actor

    torch.manual_seed(0)
    cfg = compose_config("train_dqn", TINY)
    actor = make_q_actor(build_network(cfg))
    loss = DQNLoss(actor, loss_function="l2", delay_value=True)
    loss.make_value_estimator(gamma=0.99)
    env = make_env(dict(cfg.env), seed=0)
    batch = env.rollout(32, break_when_any_done=False)
    optimizer = torch.optim.Adam(loss.parameters(), lr=1e-3)
    values = []
    for _ in range(60):
        out = loss(batch.clone())
        optimizer.zero_grad()
        out["loss"].backward()
        optimizer.step()
        values.append(out["loss"].item())
    assert values[-1] < 0.5 * values[0]


@pytest.mark.parametrize("input_type", ["rgb", "semantic", "depth"])
def test_the_replay_buffer_stores_uint8_images_and_replays_them_as_floats(compose_config, input_type):
    torch.manual_seed(0)  # the random actions of the rollout
    cfg = compose_config("train_dqn", [*TINY, f"env.input={input_type}", "train.n_steps=1"])
    env = make_env(dict(cfg.env), seed=0)
    rollout = env.rollout(8, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(8, dtype=torch.long)
    learner = Learner(cfg)
    learner.store(rollout.unsqueeze(0))
    assert learner.buffer.storage[:]["image"].dtype == torch.uint8
    replayed = learner.buffer.sample()
    index = replayed["index"]
    unpacked = unpack_images(replayed)
    exact = input_type != "depth"  # rgb came from uint8 and semantic is one-hot; depth is rounded to 1/255
    for key in ("image", ("next", "image")):
        atol = 0 if exact else 0.5 / 255 + 1e-6  # half a step, plus float32 rounding at a step's middle
        torch.testing.assert_close(unpacked[key], rollout[key][index], atol=atol, rtol=0)
    assert learner.update(1)["loss"] > 0


RECURRENT = ["model.recurrent_hidden=16", "train.sequence_length=8", "train.sequence_warmup=2"]


def test_a_recurrent_learner_replays_one_workers_steps_as_sequences_from_their_stored_hidden_state(compose_config):
    torch.manual_seed(0)
    cfg = compose_config("train_dqn", [*TINY, *RECURRENT, "train.n_steps=3", "env.max_steps=12"])
    learner = Learner(cfg)
    env = make_training_env(dict(cfg.env), seed=0, recurrent_state=tuple(recurrent_state_transforms(learner.actor)))
    with torch.no_grad():
        rollout = env.rollout(35, learner.explore, break_when_any_done=False)  # episodes of <= 12 steps
    assert rollout["is_init"][1:].sum() >= 2
    rollout["collector", "traj_ids"] = rollout["is_init"].squeeze(-1).cumsum(0)
    learner.store(rollout.unsqueeze(0))  # the n-step transform holds the last 3 back: 32 steps, 4 sequences
    stored = unpack_images(learner.buffer.storage[:])
    assert stored.shape == (4, 8) and learner.stored_transitions == 32
    flat = stored.reshape(-1)
    torch.testing.assert_close(flat["image"], rollout["image"][:32], atol=0.5 / 255 + 1e-6, rtol=0)
    torch.testing.assert_close(flat["recurrent_state"], rollout["recurrent_state"][:32])
    assert torch.equal(flat["next", "is_init"], flat["is_init"])  # the target's pass resets where this one does
    assert stored["loss_mask"].tolist() == [[False] * 2 + [True] * 6] * 4
    done = rollout["next", "done"].squeeze(-1)
    for t in range(32):  # a 3-step window ends 3 steps on or at its episode's end; its next hidden state is that step's
        last = next((j for j in range(t, t + 3) if done[j]), t + 2)
        torch.testing.assert_close(flat["next", "recurrent_state"][t], rollout["next", "recurrent_state"][last])
        torch.testing.assert_close(flat["next", "image"][t], rollout["next", "image"][last], atol=0.5 / 255 + 1e-6,
                                   rtol=0)  # fmt: skip
    # the loss's two passes, as DQNLoss makes them, give the Q-values the acting network computed at collection:
    # the online one from the stored states, the target's over the next observations from the stored next states
    with torch.no_grad(), set_recurrent_mode(True):
        online = learner.loss.value_network(stored.clone(False))
        following = learner.loss.value_network(step_mdp(online, keep_other=False))
    torch.testing.assert_close(online["action_value"].reshape(-1, 3), rollout["action_value"][:32])
    ahead = [t for t in range(32) if not done[t : t + 3].any()]  # windows that end 3 steps on
    torch.testing.assert_close(following["action_value"].reshape(-1, 3)[ahead], rollout["action_value"][3:35][ahead])
    assert learner.buffer.sample().shape == (2, 8)  # batch_size 16 = 2 sequences of 8
    gru = learner.actor[1].gru
    before = gru.weight_hh_l0.detach().clone()
    assert np.isfinite(learner.update(1)["loss"])
    assert not torch.equal(before, gru.weight_hh_l0)  # the loss reaches the recurrent weights


def test_a_one_frame_network_on_replayed_sequences_takes_the_one_frame_loss_without_the_warm_up_steps(compose_config):
    torch.manual_seed(0)
    cfg = compose_config("train_dqn", [*TINY, "train.sequence_replay=true", "train.sequence_length=8",
                                       "train.sequence_warmup=2", "train.n_steps=3", "env.max_steps=12"])  # fmt: skip
    learner = Learner(cfg)
    with torch.no_grad():
        rollout = make_training_env(dict(cfg.env), seed=0).rollout(35, learner.explore, break_when_any_done=False)
    rollout["collector", "traj_ids"] = rollout["next", "done"].squeeze(-1).roll(1).cumsum(0)
    learner.store(rollout.unsqueeze(0))
    assert learner.buffer.storage[:].shape == (4, 8) and learner.stored_transitions == 32
    batch = unpack_images(learner.buffer.sample())
    assert batch.shape == (2, 8) and "recurrent_state" not in batch
    kept = batch["loss_mask"].reshape(-1)
    assert kept.tolist() == ([False] * 2 + [True] * 6) * 2
    with torch.no_grad():
        on_sequences = learner.loss(batch.clone())["loss"]
        on_transitions = learner.loss(batch.reshape(-1)[kept].clone())["loss"]  # the same 12 as a flat batch
    torch.testing.assert_close(on_sequences, on_transitions)
    card = "\n".join(describe_training({"config": OmegaConf.to_container(cfg), "frames": 0, "updates": 0,
                                         "wall_time_s": 60.0}))  # fmt: skip
    assert "replayed sequences of 8 consecutive steps" in card


@pytest.mark.slow
def test_a_recurrent_dqn_trains_resumes_with_its_sequences_and_evaluates(compose_config, tmp_path, capsys):
    # a spawned worker first (its policy is rebuilt there from meta-device weights), then in-process; with the skip
    recurrent = [*TINY, *RECURRENT, "model.recurrent_skip=true", "train.num_workers=1"]
    first = compose_config("train_dqn", [*recurrent, "train.frames=128", "train.collector=multiasync"])
    check_config(first, validate)
    train(first, tmp_path)
    second = compose_config("train_dqn", [*recurrent, "train.frames=192"])
    summary = train(second, tmp_path)
    assert "replay buffer restored: 128 transitions" in capsys.readouterr().out
    assert summary["frames"] == 192 and summary["updates"] > 0
    actor, saved_cfg = load_dqn(tmp_path / "checkpoints" / "dqn.pt")
    assert saved_cfg.model.recurrent_hidden == 16
    plain = evaluate_policy("drqn", actor, saved_cfg.env, "seen", 3, 7, 0, tmp_path)
    probed = evaluate_policy("drqn", actor, saved_cfg.env, "seen", 3, 7, 0, tmp_path, reliance={"max_distance_m": 3.0,
                             "min_pixels": 1})  # fmt: skip
    assert probed["camera_reliance"]["states"] > 0  # the counterfactuals ran, and left the hidden state alone:
    assert probed["trials_detail"] == plain["trials_detail"]
    card = "\n".join(describe_training(load_checkpoint(tmp_path, "dqn")))
    assert "a GRU of 16 units" in card and "sequences of 8 steps" in card
    with pytest.raises(CheckpointError, match="recurrent DQN"):  # what distill and real_demo load
        load_one_frame_dqn(tmp_path / "checkpoints" / "dqn.pt")
    explain = compose_config("explain", [f"runs.seed0.dqn={tmp_path / 'checkpoints' / 'dqn.pt'}"])
    with pytest.raises(ConfigError, match="runs.seed0.dqn: .* is a recurrent DQN"):
        check_config(explain, validate_explain)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["train.batch_size=20"], "train.batch_size .* multiple of train.sequence_length"),
        (["train.frames_per_batch=8"], "train.frames_per_batch / train.num_workers"),
        (["train.prioritized_replay=true"], "train.prioritized_replay: not implemented for replayed sequences"),
        (["train.teacher_labels.weight=1"], "train.teacher_labels.weight: not implemented for replayed sequences"),
        (
            ["model.recurrent_hidden=0", "train.sequence_replay=true", "train.prioritized_replay=true"],
            "train.prioritized_replay: not implemented for replayed sequences",
        ),
        (["train.sequence_warmup=8"], "train.sequence_warmup must be in"),
        (["model.recurrent_hidden=-1"], "model.recurrent_hidden must be 0"),
    ],
)
def test_bad_recurrent_configs_fail_fast_naming_the_key(compose_config, overrides, message):
    with pytest.raises(ConfigError, match=message):
        check_config(compose_config("train_dqn", [*TINY, *RECURRENT, *overrides]), validate)


def test_prioritized_replay_draws_transitions_in_proportion_to_their_td_error(compose_config, monkeypatch):
    torch.manual_seed(0)
    cfg = compose_config("train_dqn", [*TINY, "train.n_steps=1", "train.prioritized_replay=true",
                                       "train.priority_alpha=1.0", "train.priority_beta=1.0"])  # fmt: skip
    rollout = make_env(dict(cfg.env), seed=0).rollout(32, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(32, dtype=torch.long)
    learner = Learner(cfg)
    learner.store(rollout.unsqueeze(0))
    assert learner.buffer.sample()["priority_weight"].unique().numel() == 1  # new transitions: equal priorities
    replayed, sample = [], learner.buffer.sample
    monkeypatch.setattr(learner.buffer, "sample", lambda: replayed.append(sample()) or replayed[-1])
    learner.update(1)
    monkeypatch.undo()
    td_error = dict(zip(replayed[0]["index"].tolist(), replayed[0]["td_error"].flatten().tolist(), strict=True))
    draws = learner.buffer.sample(20000)
    counts = torch.bincount(draws["index"], minlength=32).float()
    indices = sorted(td_error)  # alpha 1: P(i) is proportional to the squared TD error the update wrote
    assert np.corrcoef([td_error[i] for i in indices], counts[indices])[0, 1] > 0.95
    rare, common = min(indices, key=td_error.get), max(indices, key=td_error.get)
    weight = {int(i): float(w) for i, w in zip(draws["index"], draws["priority_weight"], strict=True)}
    assert common in weight and (rare not in weight or weight[rare] > weight[common])  # beta 1: rarer weighs more


def test_drq_shifts_the_images_that_the_loss_replays_and_nothing_else(compose_config, monkeypatch):
    torch.manual_seed(0)
    cfg = compose_config("train_dqn", [*TINY, "env.input=rgb", "train.n_steps=1", "train.image_shift=2"])
    rollout = make_env(dict(cfg.env), seed=0).rollout(32, break_when_any_done=False)
    rollout["collector", "traj_ids"] = torch.zeros(32, dtype=torch.long)
    learner = Learner(cfg)
    learner.store(rollout.unsqueeze(0))
    replayed, forward = [], learner.loss.forward
    monkeypatch.setattr(learner.loss, "forward", lambda batch: replayed.append(batch.clone()) or forward(batch))
    learner.update(1)
    batch = replayed[0]
    stored = unpack_images(learner.buffer.storage[batch["index"]])
    for key in ("subgoal_features", "action", ("next", "reward"), ("next", "subgoal_features")):
        assert torch.equal(batch[key], stored[key]), key
    for key in ("image", ("next", "image")):
        source = torch.nn.functional.pad(stored[key], (2,) * 4, mode="replicate")
        crops = [[torch.equal(batch[key][i], source[i, :, top : top + 16, left : left + 16])
                  for top in range(5) for left in range(5)] for i in range(len(batch))]  # fmt: skip
        assert all(any(row) for row in crops), key  # every replayed image: a crop within 2 px of its stored one
        assert not torch.equal(batch[key], stored[key]), key  # and some of them moved
    card = "\n".join(describe_training({"config": OmegaConf.to_container(cfg), "frames": 0, "updates": 0,
                                         "wall_time_s": 60.0}))  # fmt: skip
    assert "replayed images shifted by up to 2 px" in card


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("env.input=thermal", "env.input"),
        ("train.lr=-0.001", "train.lr"),
        ("train.buffer_size=8", "train.buffer_size"),
        ("train.gamma=1.5", "train.gamma"),
        ("train.num_workers=0", "train.num_workers"),
        ("train.loss=huber", "train.loss"),
        ("train.eps_init=0.05", "train.eps_end"),
        ("seed=999999", "eval_seed"),
        ("env.image_size=0", "env.image_size"),
        ("train.collector=spark", "train.collector"),
        ("env.appearance=real", "env.appearance"),
        ("train.n_steps=0", "train.n_steps"),
        ("train.max_minutes=0", "train.max_minutes"),
        ("train.select_top_k=-1", "train.select_top_k"),
        ("train.replay_images=float16", "train.replay_images"),
        ("env.frame_stack=0", "env.frame_stack"),
        ("train.priority_alpha=1.5", "train.priority_alpha"),
        ("env.obstacle_memory=-2", "env.obstacle_memory"),
        ("env.subgoal_lookahead=-1", "env.subgoal_lookahead"),
        ("train.stall_limit=-1", "train.stall_limit"),
        ("train.image_shift=-1", "train.image_shift"),
        ("train.image_shift=32", "train.image_shift"),  # half of the 64 px image
    ],
)
def test_bad_configs_fail_fast_naming_the_key(compose_config, override, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        check_config(compose_config("train_dqn", [override]), validate)


def test_the_final_selection_needs_episodes_below_the_navigation_seeds(compose_config):
    selecting = ["train.select_top_k=3"]
    with pytest.raises(ConfigError, match=r"train\.select_episodes must be a positive integer"):
        check_config(compose_config("train_dqn", [*selecting, "train.select_episodes=0"]), validate)
    with pytest.raises(ConfigError, match=r"up to 2100050, into seeds\.navigation \(2000000\)"):
        check_config(compose_config("train_dqn", [*selecting, "eval_seed=1600000"]), validate)
    check_config(compose_config("train_dqn", ["eval_seed=1600000"]), validate)  # no selection: its 10 episodes fit


def test_the_clutter_preset_is_the_recipe_of_the_v16_clutter_agent(compose_config):
    v16 = "outputs/reference/probes_clutter/v16_crash15/best.pt"  # docs/dqn.md
    stored = stored_config(load_checkpoint(v16, "dqn"))
    cfg = compose_config("train_dqn", ["preset=clutter"])
    check_config(cfg, validate)
    composed, recipe = OmegaConf.to_container(cfg, resolve=True), OmegaConf.to_container(stored)
    assert recipe["train"].pop("select_last") is False  # added since; it picks best.pt, it trains nothing
    assert composed["train"].pop("select_last") is True
    for key in TRAINING_KEYS:
        assert composed[key] == recipe[key], key
    assert cfg.train.lr == 2.5e-4 and cfg.train.eval_episodes == 20  # the paper preset's, under the recipe


def test_the_memory_margin_preset_is_the_recipe_of_the_best_clutter_navigator(compose_config):
    v48 = "outputs/reference/probes_clutter/v48_collision_margin/dqn_semantic_memory_margin.pt"
    recipe = OmegaConf.to_container(stored_config(load_checkpoint(v48, "dqn")))
    cfg = compose_config("train_dqn", ["preset=memory_margin"])
    check_config(cfg, validate)
    composed = OmegaConf.to_container(cfg, resolve=True)
    for key in TRAINING_KEYS:
        assert composed[key] == recipe[key], key


def test_ray_collector_actors_must_fit_a_local_ray(compose_config):
    ray = ["train.collector=ray", "train.num_workers=2", "train.ray.num_cpus=1"]
    with pytest.raises(ConfigError, match=r"train\.ray\.num_cpus"):
        check_config(compose_config("train_dqn", ray), validate)
    with pytest.raises(ConfigError, match=r"train\.ray\.cpus_per_worker"):
        check_config(compose_config("train_dqn", [*ray, "train.ray.cpus_per_worker=0"]), validate)
    check_config(compose_config("train_dqn", [*ray, "train.ray.address=auto"]), validate)  # a cluster has its own CPUs


@pytest.mark.slow
def test_learns_to_reach_a_goal_ahead_in_an_empty_room(compose_config, tmp_path):
    layout = tmp_path / "goal_ahead.yaml"
    layout.write_text(yaml.safe_dump({"name": "goal_ahead", "size": [5.0, 5.0], "start": [1.0, 2.5, 0.0],
                                      "goal": [4.0, 2.5]}))  # fmt: skip
    overrides = [
        f"env.layout=[{layout}]", "env.clutter.max_count=0", "env.image_size=16", "env.max_steps=40",
        "env.planner_min_iterations=100",  # an empty room: RRT*'s refinement took a quarter of the test
        "model.channels=[8,16,16]",
        # in-process: at 8 updates per 32 frames this toy's greedy policy changes from batch to batch, and
        # multiasync's workers act one batch behind (measured: agreement 0.5 with the current weights, 0.94-1.0
        # with the last sync's), which this 8000-frame budget does not absorb
        "model.hidden=32", "train.frames=4000", "train.num_workers=1", "train.collector=multisync",
        "train.frames_per_batch=32",
        # 2000 updates on 4000 frames: collecting took half of the 8000-frame version's time, and on `vm` the
        # final greedy policy reached the goal in 4 of 4 runs (seeds 0-3) with these, in 2 of 4 with 8 updates
        # per batch (1000 updates)
        "train.batch_size=32", "train.learning_starts=256", "train.updates_per_batch=16", "train.lr=1e-3",
        "train.loss=l2", "train.eps_frames=2000", "train.eps_init=1.0", "train.eps_end=0.05",
        # gamma 0.9 and a step cost widen the gap between forward and a turn (with 0.99 and no cost, a turn is
        # worth 0.99 of a forward step's value): on an AMD EPYC `vm` the final greedy policy reached the goal
        # with 0.99 and no cost in 0 of 2 runs (seed 0; seed 1 with an evaluation every 1000 frames), with
        # these in 4 of 4 (seeds 0-3)
        "train.gamma=0.9", "env.rewards.step=-1",
        "train.target_update_interval=50", "train.eval_episodes=5", "train.eval_every_frames=100000",
        "train.checkpoint_every_frames=100000",
    ]  # fmt: skip
    cfg = compose_config("train_dqn", overrides)
    env = make_env(dict(cfg.env))
    random_rate = summarize(run_trials(env, None, range(1000, 1020)))["success_rate"]
    summary = train(cfg, tmp_path)
    assert random_rate <= 0.2
    assert summary["eval"]["success_rate"] >= 0.8, summary


@pytest.mark.slow
def test_weights_and_epsilon_reach_the_collector_workers_only_when_synced_and_an_exited_worker_is_named(
    compose_config,
):
    """The env in two spawned workers, each with its own scene: stacked batches of network inputs whose episodes
    end and reset. The other parts share this collector (two spawned workers take ~20 s to start): a weight
    update to a worker that has exited fails at once naming it, where torchrl would wait its 60 s
    acknowledgement timeout for an answer that cannot come."""
    import os
    import signal
    import time
    from functools import partial

    from tensordict.nn import TensorDictSequential
    from torchrl.modules import EGreedyModule

    from abn_torchrl.agents import build_network
    from abn_torchrl.collectors import CollectorError, make_collector, sync_weights
    from abn_torchrl.modules import make_q_actor
    from abn_torchrl.train_dqn import make_training_env

    cfg = compose_config("train_dqn", TINY)
    network = build_network(cfg)
    actor = make_q_actor(network)
    egreedy = EGreedyModule(actor.spec, eps_init=1.0, eps_end=0.0, annealing_num_steps=1)
    env_fn = partial(make_training_env, dict(cfg.env), 1)
    collector = make_collector("multisync", env_fn, TensorDictSequential(actor, egreedy), [{"seed": 0}, {"seed": 1}],
                               frames_per_batch=40, total_frames=-1)  # fmt: skip
    batches = iter(collector)
    first = next(batches)
    assert first["action"].unique().numel() > 1  # epsilon 1: random actions
    egreedy.step(1)  # epsilon -> 0
    with torch.no_grad():
        network.head[-1].bias.copy_(torch.tensor([0.0, 0.0, 1e6]))  # greedy action: always 2
    before_sync = [next(batches)]  # workers may have started this batch before the change: it proves nothing
    unsynced = next(batches)
    sync_weights(collector)
    after_sync = [next(batches), next(batches)]
    after = after_sync[-1]
    assert unsynced["action"].unique().numel() > 1  # the learner's changes are not read in place
    assert egreedy.eps.item() == 0.0
    assert (after["action"] == 2).all()
    batches_seen = [first, *before_sync, unsynced, *after_sync]
    assert all(b.batch_size == (2, 20) and b["next", "image"].shape[-3:] == (3, 16, 16) for b in batches_seen)
    images = torch.cat([b["image"].reshape(-1, 3, 16, 16) for b in batches_seen])
    assert torch.allclose(images.sum(1), torch.ones(1))  # one-hot semantics in every frame of both workers
    done = torch.stack([b["next", "done"].squeeze(-1) for b in batches_seen], 1).reshape(2, -1)
    assert done.any(1).all()  # each worker's episodes ended (at most 40 steps of 120) and were reset
    assert not torch.equal(first["image"][0], first["image"][1])  # two seeds: two different episodes

    os.kill(collector.procs[1].pid, signal.SIGKILL)
    collector.procs[1].join(timeout=10)
    started = time.monotonic()
    try:
        with pytest.raises(CollectorError, match=r"\(worker 1 is not running\): its process exited"):
            sync_weights(collector)
        assert time.monotonic() - started < 5
    finally:
        collector.shutdown()


def test_the_periodic_evaluation_crashes_at_the_robots_own_radius_whatever_the_training_margin(
    compose_config, tmp_path
):
    cfg = compose_config("train_dqn", [*TINY, "env.collision_margin=0.1"])
    learner = Learner(cfg)
    env_cfg = OmegaConf.to_container(cfg.env, resolve=True)
    assert make_training_env(env_cfg).base_env.core.config.collision_margin == 0.1  # the collectors' env
    evaluation = PeriodicEvaluation(cfg, env_cfg, None, tmp_path, learner.actor)
    assert evaluation.env.base_env.core.config.collision_margin == 0.0  # periodic checks and the final selection


def test_best_pt_is_the_top_candidate_reevaluated_on_fresh_episodes(compose_config, tmp_path):
    cfg = compose_config("train_dqn", [*TINY, "train.frames=128", "train.num_workers=1", "train.eval_every_frames=32",
                                       "train.select_top_k=2", "train.select_episodes=2"])  # fmt: skip
    check_config(cfg, validate)
    summary = train(cfg, tmp_path)
    candidates = sorted((tmp_path / "checkpoints" / "candidates").iterdir())
    selection = summary["selection"]
    # 4 evaluations, the 2 best kept, and the final weights (train.select_last) if they are not among them
    assert len(candidates) == len(selection["candidates"]) in (2, 3)
    assert summary["frames"] in [c["frames"] for c in selection["candidates"]]
    assert {c["path"] for c in selection["candidates"]} == {str(p) for p in candidates}
    assert all(c["reevaluated"]["trials"] == 2 for c in selection["candidates"])
    chosen = next(c for c in selection["candidates"] if c["frames"] == selection["chosen_frames"])
    assert (tmp_path / "checkpoints" / "best.pt").read_bytes() == Path(chosen["path"]).read_bytes()
    assert load_checkpoint(tmp_path, "dqn")["selection"] == selection  # a resume does not select again
