"""Checkpoint configs written before an option existed load with the value that reproduces how they were trained."""

from __future__ import annotations

from abn_torchrl.agents import stored_config


def test_options_added_since_a_checkpoint_get_the_values_it_was_trained_with_at_any_depth():
    v29 = {"frames": 30000, "ratio": 0.25, "margin": 0.8, "weight": 1.0, "pretrain_updates": 5000}  # no teacher yet
    cfg = stored_config({"config": {"env": {"shader": "minimal"}, "train": {"lr": 1e-4, "demos": v29}}})
    assert cfg.train.demos.teacher == "oracle" and cfg.train.demos.frames == 30000  # the only teacher then
    assert cfg.train.lr == 1e-4 and cfg.train.stall_limit == 0 and cfg.env.stall_meter == 0
    assert "shader" not in cfg.env and "model" not in cfg  # a group the checkpoint lacks is not invented
    older = stored_config({"config": {"train": {"lr": 1e-4}}})
    assert older.train.demos.frames == 0 and older.train.demos.teacher == "oracle"
    assert older.train.teacher_labels.weight == 0.0
