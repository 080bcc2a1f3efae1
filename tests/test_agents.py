"""Checkpoint configs: options added since a checkpoint was written load with the value it was trained with, and a
trained agent acts in its training env without the training-only shaping."""

from __future__ import annotations

from pathlib import Path

from abn_torchrl.agents import deployed_env, load_dqn_ensemble, stored_config
from abn_torchrl.checkpoint import load_checkpoint

ROOT = Path(__file__).resolve().parents[1]


def test_options_added_since_a_checkpoint_get_the_values_it_was_trained_with_at_any_depth():
    v29 = {"frames": 30000, "ratio": 0.25, "margin": 0.8, "weight": 1.0, "pretrain_updates": 5000}  # no teacher yet
    cfg = stored_config({"config": {"env": {"shader": "minimal"}, "train": {"lr": 1e-4, "demos": v29}}})
    assert cfg.train.demos.teacher == "oracle" and cfg.train.demos.frames == 30000  # the only teacher then
    assert cfg.train.lr == 1e-4 and cfg.train.stall_limit == 0 and cfg.env.stall_meter == 0
    assert "shader" not in cfg.env and "model" not in cfg  # a group the checkpoint lacks is not invented
    older = stored_config({"config": {"train": {"lr": 1e-4}}})
    assert older.train.demos.frames == 0 and older.train.demos.teacher == "oracle"
    assert older.train.teacher_labels.weight == 0.0


def test_the_committed_semantic_seeds_read_the_same_observations_and_form_an_ensemble():
    """Two of the three were written before ``env.frame_stack`` existed: it is filled in, so they compare equal."""
    paths = ["checkpoints/dqn_semantic.pt", "checkpoints/dqn_semantic_seed1.pt", "checkpoints/dqn_semantic_seed2.pt"]
    assert [stored_config(load_checkpoint(ROOT / path, "dqn")).env.frame_stack for path in paths] == [1, 1, 1]
    actor, configs = load_dqn_ensemble([str(ROOT / path) for path in paths])
    assert len(actor.module[0].module.members) == 3 and [c.env.input for c in configs] == ["semantic"] * 3


def test_a_trained_agent_is_deployed_at_its_true_radius_in_its_training_env():
    cfg = stored_config({"config": {"env": {"collision_margin": 0.08, "obstacle_memory": 24, "input": "semantic"}}})
    env = deployed_env(cfg)
    assert env["collision_margin"] == 0.0 and cfg.env.collision_margin == 0.08  # the stored config is kept
    assert env["obstacle_memory"] == 24 and env["input"] == "semantic" and env["stall_meter"] == 0
