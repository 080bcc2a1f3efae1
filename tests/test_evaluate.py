"""The evaluate command line: Seen, Unseen and Real (proxy) columns, the follower row, camera reliance,
determinism, env overrides, refused configs."""

from __future__ import annotations

import json
import re
import sys

import pytest
import torch
from omegaconf import OmegaConf

from abn_torchrl.app import check_config
from abn_torchrl.checkpoint import load_checkpoint, save_checkpoint
from abn_torchrl.config import ConfigError, compose_app
from abn_torchrl.evaluate import (
    agent_name,
    env_overrides,
    evaluate_baseline,
    evaluate_checkpoint,
    evaluate_policy,
    evaluation_config,
    validate,
    write_navigation,
)
from abn_torchrl.evaluate import main as evaluate_main
from abn_torchrl.train_segnet import SegNetJob
from abn_torchrl.train_segnet import run as train_segnet_run

TINY_SEGNET = ["env.layout=[living_room]", "env.image_size=16", "env.planner_min_iterations=200",
               "segnet.channels=[4,8]", "segnet.train_images=12", "segnet.val_images=4", "segnet.epochs=1",
               "segnet.grid_images=1"]  # fmt: skip
REAL_PROXY = {"appearance": "real", "jitter_m": 0.1, "jitter_deg": 5.0}
HOMES = {"seen": ["living_room"], "unseen": ["studio_flat"]}


@pytest.fixture(scope="module")
def tiny_segnet(tmp_path_factory):
    """A real, tiny SegNet checkpoint for the tiny agent's 16 px images."""
    cfg = compose_app("train_segnet", TINY_SEGNET)
    run_dir = tmp_path_factory.mktemp("tiny_segnet")
    train_segnet_run(SegNetJob.from_config(cfg), run_dir)
    return run_dir / "checkpoints" / "segnet.pt"


@pytest.mark.slow
def test_seen_unseen_and_real_proxy_columns_in_one_table(tiny_dqn_run, tiny_segnet, tmp_path, monkeypatch):
    args = [
        f"checkpoint={tiny_dqn_run / 'checkpoints' / 'dqn.pt'}",
        "trials=2",
        "real_trials_in_table=1",
        "baselines=[follower]",  # the oracle's rows plan RRT* on the true map each trial: the follower's row suffices
        f"real_proxy.segnet={tiny_segnet}",
        f"hydra.run.dir={tmp_path}",
    ]
    monkeypatch.setattr(sys, "argv", ["evaluate", *args])
    evaluate_main()  # in-process: the command line without a 5 s start-up
    results = json.loads((tmp_path / "navigation.json").read_text())
    by_row = {(r["agent"], r["column"]): r for r in results}
    agent = next(r["agent"] for r in results if r["checkpoint"])
    seen, unseen, real = (by_row[agent, column] for column in ("seen", "unseen", "real"))
    assert (seen["appearance"], unseen["appearance"], real["appearance"]) == ("sim", "sim", "real")
    assert unseen["layouts"] == ["studio_flat", "kitchen_diner", "hall_office"]
    assert real["layouts"] == seen["layouts"] == ["living_room", "living_dining", "bedroom_corridor"]
    assert real["segnet"] == str(tiny_segnet) and seen["segnet"] is None
    seeds = [t["seed"] for t in seen["trials_detail"]]
    assert seeds == [t["seed"] for t in real["trials_detail"]] == [2000000, 2000001]
    follower = by_row["follower", "seen"]
    assert follower["checkpoint"] is None and follower["input"] == "blind"
    assert follower["collisions"] == follower["clutter_collisions"] == 2  # the clutter on the path stops it
    assert "camera_reliance" in seen and "camera_reliance" not in real and "camera_reliance" not in follower
    table = (tmp_path / "navigation.md").read_text()
    table_one, every_trial = table.split("Every trial")
    assert "# of success trials Seen | # of success trials Unseen | # of success trials Real" in table_one
    row = next(line for line in table_one.splitlines() if line.startswith("| Semantic Segmentation |"))
    assert row.split(" | ")[2].endswith("/2") and row.split(" | ")[4].endswith("/1")  # seen 2 trials, real the first 1
    assert any(line.startswith("| Blind (no camera) | follower |") for line in table_one.splitlines())
    assert "SPL Seen | SPL Unseen | SPL Real" in every_trial and "Camera reliance" in every_trial
    assert (tmp_path / "camera_reliance.png").stat().st_size > 0
    assert list((tmp_path / "trajectories").glob("tiny_dqn*_real_*_seed2000000_*.png"))
    assert list((tmp_path / "trajectories").glob("tiny_dqn*_seen_*_seed2000000_*.png"))


def test_real_proxy_trials_are_deterministic(tiny_dqn_run, tiny_segnet, tmp_path):
    checkpoint = str(tiny_dqn_run / "checkpoints" / "dqn.pt")
    real_proxy = {"env": REAL_PROXY, "segnet": str(tiny_segnet)}
    first, second = (evaluate_checkpoint(checkpoint, "real", 2, 2000000, 0, tmp_path / name, HOMES,
                                         real_proxy=real_proxy) for name in ("a", "b"))  # fmt: skip
    assert first["trials_detail"] == second["trials_detail"]
    assert first["column"] == "real" and first["input"] == "semantic"


def test_camera_reliance_is_zero_for_a_policy_that_never_looks(tmp_path):
    env = OmegaConf.merge(configured("checkpoint=x").env, {"layout": ["living_room"], "image_size": 16})
    follower = evaluate_baseline("follower", env, "seen", 2, 2000000, 0, tmp_path, HOMES)
    assert follower["successes"] == 0
    blind = OmegaConf.merge(env, {"input": "blind", "extra_sensors": ["semantic"]})
    probed = evaluate_policy("follower", "follower", blind, "seen", 2, 2000000, 0, tmp_path,
                             reliance={"max_distance_m": 1.5, "min_pixels": 8})  # fmt: skip
    reliance = probed["camera_reliance"]
    assert reliance["states"] > 0 and reliance["changed"] == 0  # its action never depends on the picture


def test_a_row_names_the_walkers_of_its_task(tmp_path):
    env = OmegaConf.merge(configured("checkpoint=x").env, {"layout": ["living_room"], "image_size": 16})
    assert evaluate_baseline("follower", env, "seen", 1, 2000000, 0, tmp_path, HOMES)["walkers"] == 0
    walking = OmegaConf.merge(env, {"clutter": {"walkers": 1}})
    assert evaluate_baseline("follower", walking, "seen", 1, 2000000, 0, tmp_path, HOMES)["walkers"] == 1


def test_the_replanner_row_reaches_the_goals_the_follower_hits_and_is_labelled_as_reading_the_camera(tmp_path):
    env = OmegaConf.merge(configured("checkpoint=x").env, {"layout": ["living_room"], "image_size": 16})
    replanner = evaluate_baseline("replanner", env, "seen", 2, 2000000, 0, tmp_path, HOMES)
    assert replanner["successes"] == 2 and replanner["collisions"] == 0  # the follower: 0 of these 2 (above)
    assert replanner["input"] == "entity_ids" and replanner["checkpoint"] is None
    table = write_navigation([replanner], tmp_path, 2, 2000000, real_trials=1)
    assert "| Entity ids (perfect detector) | replanner | 2/2 |" in table


def configured(*overrides: str):
    """The evaluate config the command line ``overrides`` would give."""
    return compose_app("evaluate", overrides)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("+env_overrides.input=depth", "env_overrides.input cannot be overridden: the checkpoint's network"),
        ("+env_overrides.appearance=real", "env_overrides.appearance cannot be overridden: the columns pick"),
        ("+env_overrides.max_stepz=9", "env: HomeNavConfig.__init__() got an unexpected keyword argument 'max_stepz'"),
        ("columns=[seen,lab]", "columns: unknown or empty ['lab']"),
        ("baselines=[psychic]", "baselines: unknown or empty ['psychic']"),
        ("homes.unseen=[living_room]", "homes.unseen: "),
        ("homes.seen=[nowhere]", "homes.seen: unknown layout 'nowhere'"),
        ("reliance.max_distance_m=abc", "reliance.max_distance_m must be a number"),
        ("real_proxy.segnet=checkpoints/segnet.pt", "trained on 64 px images"),
        ("real_proxy.segnet=nothing.pt", "real_proxy.segnet: checkpoint nothing.pt does not exist"),
        ("real_proxy.env.appearance=sim", "real_proxy.env.appearance must be a held-out appearance"),
        ("real_trials_in_table=0", "real_trials_in_table must be a positive integer"),
        ("seed=0", "seed: episode seeds [0, 50) overlap the seeds of the training run of"),
        ("seed=999990", "seed: episode seeds [999990, 1000040) overlap the seeds of the training run of"),  # its evals
    ],
)
def test_bad_values_are_refused_before_any_trial(tiny_dqn_run, override, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        check_config(configured(f"checkpoint={tiny_dqn_run / 'checkpoints' / 'dqn.pt'}", override), validate)


def test_trials_on_the_segnet_views_are_refused(tiny_dqn_run, tiny_segnet):
    checkpoint = f"checkpoint={tiny_dqn_run / 'checkpoints' / 'dqn.pt'}"
    message = "seed: episode seeds [3999999, 4000009) overlap the seeds of the views of real_proxy.segnet "
    with pytest.raises(ConfigError, match=re.escape(message + "(segnet.train_seed) [4000000, 4000012)")):
        check_config(configured(checkpoint, f"real_proxy.segnet={tiny_segnet}", "seed=3999999", "trials=10"), validate)
    check_config(
        configured(checkpoint, f"real_proxy.segnet={tiny_segnet}", "seed=3999990", "trials=10"), validate
    )  # just below


def test_a_segnet_trained_with_another_camera_is_refused(tiny_dqn_run, tiny_segnet, tmp_path):
    state = load_checkpoint(tiny_segnet, "segnet")
    state["config"]["env"]["camera_fov_deg"] = 120.0  # the agent's camera is the default 60 degrees
    wide = tmp_path / "segnet_fov120.pt"
    save_checkpoint(wide, state)
    checkpoint = f"checkpoint={tiny_dqn_run / 'checkpoints' / 'dqn.pt'}"
    message = f"real_proxy.segnet was trained on views with env.camera_fov_deg=120.0; {tiny_dqn_run / 'checkpoints'}"
    with pytest.raises(ConfigError, match=re.escape(message)):
        check_config(configured(checkpoint, f"real_proxy.segnet={wide}"), validate)


def test_env_overrides_set_over_the_checkpoints_env_and_the_task_comes_from_env():
    cfg = configured("checkpoint=checkpoints/dqn_semantic.pt", "+env_overrides.max_steps=7", "env.clutter.max_count=0")
    assert env_overrides(cfg) == {"clutter": OmegaConf.to_container(cfg.env.clutter), "subgoal_track_radius": 0.0,
                                  "collision_margin": 0.0, "replay_failed": 0.0, "max_steps": 7}  # fmt: skip


def test_the_composed_config_has_no_checkpoint_and_takes_overrides_as_the_command_line_does():
    cfg = evaluation_config(["env.clutter.max_count=1", "+env_overrides.max_steps=7"])
    assert list(cfg.checkpoint) == [] and cfg.seed == configured("checkpoint=[]").seed
    assert env_overrides(cfg)["clutter"]["max_count"] == 1 and env_overrides(cfg)["max_steps"] == 7


def test_a_missing_checkpoint_is_one_clear_error(tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["evaluate", f"checkpoint={tmp_path / 'nothing.pt'}", f"hydra.run.dir={tmp_path}"])
    with pytest.raises(SystemExit) as stopped:  # in-process: the command line's exit, without a 5 s start-up
        evaluate_main()
    message = str(stopped.value.code)
    assert "does not exist" in message and "\n" not in message and not (tmp_path / "navigation.json").exists()


def test_an_empty_checkpoint_list_runs_the_baselines_alone(tmp_path, monkeypatch):
    args = ["checkpoint=[]", "baselines=[follower]", "columns=[seen]", "trials=1", "env.image_size=16",
            f"hydra.run.dir={tmp_path}"]  # fmt: skip
    monkeypatch.setattr(sys, "argv", ["evaluate", *args])
    evaluate_main()
    rows = json.loads((tmp_path / "navigation.json").read_text())
    rows = rows if isinstance(rows, list) else [rows]
    assert [(r["agent"], r["column"], r["checkpoint"]) for r in rows] == [("follower", "seen", None)]


def test_a_runs_best_and_last_checkpoints_get_different_names(tmp_path):
    run = tmp_path / "v11_sem" / "checkpoints"
    run.mkdir(parents=True)
    assert agent_name(run / "dqn.pt") == agent_name(run.parent) == "v11_sem"
    assert agent_name(run / "best.pt") == "v11_sem_best"
    assert agent_name(tmp_path / "dqn_rgb.pt") == "dqn_rgb"


def test_epsilon_greedy_trials_repeat_for_a_seed_and_leave_the_greedy_path(tiny_dqn_run, tmp_path):
    checkpoint = str(tiny_dqn_run / "checkpoints" / "dqn.pt")
    noisy, again, greedy = (evaluate_checkpoint(checkpoint, "seen", 2, 2000000, 0, tmp_path / name, HOMES,
                                                epsilon=epsilon)
                            for name, epsilon in (("a", 0.5), ("b", 0.5), ("greedy", 0.0)))  # fmt: skip
    assert noisy["trials_detail"] == again["trials_detail"]  # the random actions are seeded by the episode
    assert noisy["agent"] == greedy["agent"] + "_eps0.5" and noisy["epsilon"] == 0.5
    assert noisy["trials_detail"] != greedy["trials_detail"]  # other actions: other returns and paths


def test_an_ensemble_of_one_agent_twice_drives_as_that_agent_and_is_named_by_its_key(tiny_dqn_run, tmp_path):
    checkpoint = str(tiny_dqn_run / "checkpoints" / "dqn.pt")
    single = evaluate_checkpoint(checkpoint, "seen", 2, 2000000, 0, tmp_path / "single", HOMES)
    twice = evaluate_checkpoint([checkpoint, checkpoint], "seen", 2, 2000000, 0, tmp_path / "twice", HOMES,
                                name="twice")  # fmt: skip
    assert twice["trials_detail"] == single["trials_detail"]  # the mean of two equal Q-values is that Q
    assert twice["agent"] == "twice" and twice["ensemble"] == [checkpoint, checkpoint]
    assert twice["checkpoint"] == f"{checkpoint} + {checkpoint}" and "ensemble" not in single


def test_ensemble_members_may_differ_in_their_rewards_and_collision_margin_alone(tiny_dqn_run, tmp_path):
    checkpoint = tiny_dqn_run / "checkpoints" / "dqn.pt"
    state = load_checkpoint(checkpoint, "dqn")
    state["config"]["env"]["rewards"]["proximity"] = -0.25  # trained on other rewards: the same observations
    state["config"]["env"]["collision_margin"] = 0.05  # and with a training-only margin
    other_rewards = tmp_path / "other_rewards.pt"
    save_checkpoint(other_rewards, state)
    state["config"]["env"]["max_steps"] = 7
    other_task = tmp_path / "other_task.pt"
    save_checkpoint(other_task, state)
    sim = [f"checkpoint={checkpoint}", "columns=[seen,unseen]"]  # the tiny agent has no SegNet of its image size
    check_config(configured(*sim, f"+ensembles.pair=[{checkpoint},{other_rewards}]"), validate)
    message = f"ensembles.pair: {other_task} cannot join an ensemble with {checkpoint}: env.max_steps is 7"
    with pytest.raises(ConfigError, match=re.escape(message)):
        check_config(configured(*sim, f"+ensembles.pair=[{checkpoint},{other_task}]"), validate)
    with pytest.raises(ConfigError, match=r"ensembles\.solo must be a list of at least two dqn checkpoints"):
        check_config(configured(*sim, f"+ensembles.solo=[{checkpoint}]"), validate)


def test_checkpoints_that_are_seeds_of_one_recipe_get_a_row_of_their_mean(tiny_dqn_run, tmp_path, monkeypatch):
    paths = []
    runs = (
        ("seed_a", 0, None, False),
        ("seed_b", 1000, None, True),
        ("other_lr", 0, 1e-3, False),
        ("other_lr_again", 0, 1e-3, True),
    )  # the last two: one run's two checkpoints, no seeds of a recipe
    for name, seed, lr, always_forward in runs:
        stored = load_checkpoint(tiny_dqn_run / "checkpoints" / "dqn.pt", "dqn")
        stored["config"]["seed"] = seed
        stored["config"]["train"]["lr"] = lr or stored["config"]["train"]["lr"]
        if always_forward:  # another network, so that the seeds' rows differ
            stored["loss"]["value_network_params.module.0.module.head.5.bias"] = torch.tensor([1e3, 0.0, 0.0])
        paths.append(str(save_checkpoint(tmp_path / f"{name}.pt", stored)))
    args = [f"checkpoint=[{','.join(paths)}]", "baselines=[]", "columns=[seen]", "homes.seen=[living_room]",
            "trials=3", "trajectory_plots_per_layout=0", f"hydra.run.dir={tmp_path / 'eval'}"]  # fmt: skip
    monkeypatch.setattr(sys, "argv", ["evaluate", *args])
    evaluate_main()
    rows = {r["agent"]: r for r in json.loads((tmp_path / "eval" / "navigation.json").read_text())}
    assert rows["seed_a"]["recipe"] == rows["seed_b"]["recipe"] != rows["other_lr"]["recipe"]
    assert rows["other_lr"]["recipe"] == rows["other_lr_again"]["recipe"]
    a, b = rows["seed_a"], rows["seed_b"]
    assert a["collisions"] != b["collisions"]
    table = (tmp_path / "eval" / "navigation.md").read_text().split("Across training seeds")[1]
    (row,) = [line for line in table.splitlines() if line.startswith("| Semantic")]
    low, high = sorted([a["successes"], b["successes"]])
    assert [cell.strip() for cell in row.strip("|").split("|")] == [
        "Semantic Segmentation", "2", "seed_a, seed_b", f"{(a['successes'] + b['successes']) / 2:.1f}/3 ({low}-{high})",
        f"{(a['collisions'] + b['collisions']) / 2:.1f}", f"{(a['spl'] + b['spl']) / 2:.2f}",
    ]  # fmt: skip
