"""Distillation end to end at a small size: dataset, branch training, checkpoint, json and figures."""

from __future__ import annotations

import json

import imageio.v2 as imageio
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from abn_torchrl.agents import load_branch, load_dqn_network
from abn_torchrl.app import check_config
from abn_torchrl.checkpoint import CheckpointError, load_checkpoint
from abn_torchrl.config import ConfigError
from abn_torchrl.distill import DistillJob, distill
from abn_torchrl.distill import validate as distill_validate
from abn_torchrl.distillation import collect_dataset, split_by_episode, validation_metrics
from abn_torchrl.modules import NavQNetwork


def test_distillation_writes_branch_metrics_and_figures(tiny_dqn_run, tiny_distill_run):
    tmp_path, result = tiny_distill_run
    saved = json.loads((tmp_path / "distill.json").read_text())
    assert saved["validation"]["states"] > 0 and 0 <= saved["validation"]["agreement"] <= 1
    assert set(saved["validation"]["per_action"]) == {"forward", "turn_left", "turn_right"}
    assert len(saved["history"]) == 2 and result["train_states"] + saved["validation"]["states"] == 300
    dqn, train_cfg = load_dqn_network(tiny_dqn_run)
    checkpoint = tmp_path / "checkpoints" / "attention_branch.pt"
    branch, cfg = load_branch(checkpoint, dqn), load_checkpoint(checkpoint, "attention_branch")["config"]
    data = collect_dataset(dqn, OmegaConf.to_container(train_cfg.env, resolve=True), cfg["distill"]["frames"],
                           cfg["distill"]["epsilon"], cfg["seed"])  # fmt: skip
    _, val = split_by_episode(data, cfg["distill"]["val_fraction"], cfg["seed"])
    reloaded = validation_metrics(branch, val)  # the saved branch is the one whose metrics were reported
    assert reloaded["per_action"] == saved["validation"]["per_action"]
    assert reloaded["kl_softmax_q_to_branch"] == pytest.approx(saved["validation"]["kl_softmax_q_to_branch"])
    for path in (tmp_path / "maps" / "per_action_average.png", tmp_path / "maps" / "subgoal_sweep.png",
                 tmp_path / "distill_curves.png"):  # fmt: skip
        image = imageio.imread(path)
        assert image.shape[0] > 100 and np.std(image) > 0
    gif = imageio.mimread(tmp_path / "maps" / "rollout_living_room.gif")
    assert len(gif) >= 2 and np.std(gif[0]) > 0
    shares = saved["attention_by_action"]
    for stats in shares.values():
        if stats["count"]:
            assert sum(stats[k] for k in ("left_third", "middle_third", "right_third")) == pytest.approx(1.0)


def test_the_same_seed_visits_the_same_states(tiny_dqn_run):
    dqn, cfg = load_dqn_network(tiny_dqn_run)
    env_cfg = OmegaConf.to_container(cfg.env, resolve=True)
    visits = []
    for global_seed in (1, 2):
        torch.manual_seed(global_seed)  # what ran before must not matter
        visits.append(collect_dataset(dqn, env_cfg, 60, 0.5, seed=3_000_123))
    assert torch.equal(visits[0]["image"], visits[1]["image"])
    assert torch.equal(visits[0]["action_value"], visits[1]["action_value"])
    other = collect_dataset(dqn, env_cfg, 60, 0.5, seed=3_000_124)
    assert not torch.equal(other["image"], visits[0]["image"])


def test_a_dqn_trained_with_a_collision_margin_is_distilled_at_its_true_radius(
    margin_dqn, compose_config, tmp_path, stop_at_env
):
    collected, stop = stop_at_env("abn_torchrl.distill.collect_dataset")
    with pytest.raises(stop):
        distill(DistillJob.from_config(compose_config("distill", [f"dqn_checkpoint={margin_dqn}"])), tmp_path / "run")
    assert collected[0]["collision_margin"] == 0.0 and collected[0]["input"] == "semantic"


BAD = [("distill.lr=0", "distill.lr"), ("distill.map_variant=max", "map_variant"),
       ("distill.val_fraction=1.5", "distill.val_fraction"),
       ("distill.temperature=-1", "distill.temperature")]  # fmt: skip


@pytest.mark.parametrize(("override", "key"), BAD)
def test_bad_distill_configs_fail_fast(compose_config, override, key):
    with pytest.raises(ConfigError, match=key):
        check_config(compose_config("distill", ["dqn_checkpoint=x", override]), distill_validate)


def test_a_branch_checkpoint_of_the_wrong_kind_or_dqn_is_a_clear_error(tiny_dqn_run, tiny_distill_run):
    dqn, _ = load_dqn_network(tiny_dqn_run)
    with pytest.raises(CheckpointError, match="holds 'dqn', expected a 'attention_branch' checkpoint"):
        load_branch(tiny_dqn_run / "checkpoints" / "dqn.pt", dqn)
    other = NavQNetwork(3, channels=(8, 16, 24), hidden=32, image_size=16)  # a feature map of other channels
    with pytest.raises(CheckpointError, match="the saved attention branch does not fit"):
        load_branch(tiny_distill_run[0] / "checkpoints" / "attention_branch.pt", other)
