"""Hydra launchers and sweepers on train_dqn: the Slurm, joblib and Optuna configs compose, and an Optuna
search runs its trials through the submitit launcher (``submitit_local``, the Slurm launcher's local twin),
maximising the success rate train_dqn's main returns, into a sqlite study; the sweep summary reads the folder."""

from __future__ import annotations

import json
import sys

import optuna
import pytest
import yaml

from abn_torchrl.config import compose_app
from abn_torchrl.sweep_summary import main as summarize_sweep
from abn_torchrl.train_dqn import main as train_dqn_main

TINY = [
    "env.layout=[empty_room]", "env.image_size=16", "env.max_steps=20", "model.channels=[8,8,8]", "model.hidden=16",
    "train.frames=64", "train.num_workers=1", "train.collector=multisync", "train.frames_per_batch=32",
    "train.batch_size=16", "train.learning_starts=32", "train.eval_episodes=1",
]  # fmt: skip
SEARCHED = {"train.lr", "train.target_update_interval", "train.eps_frames", "train.eps_end"}


def hydra_config(overrides: list[str]):
    return compose_app("train_dqn", overrides, return_hydra_config=True).hydra


def test_the_slurm_launcher_config_has_the_keys_users_override():
    launcher = hydra_config(["hydra/launcher=slurm", "hydra.launcher.partition=cpu"]).launcher
    assert launcher._target_.endswith("submitit_launcher.SlurmLauncher")
    assert launcher.partition == "cpu" and launcher.cpus_per_task == 3 and launcher.timeout_min == 120
    assert launcher.submitit_folder.endswith("/.submitit/%j")


def test_the_slurm_launcher_gets_the_cpus_from_train_num_workers():
    from hydra.utils import instantiate

    cfg = compose_app("train_dqn", ["hydra/launcher=slurm", "train.num_workers=4"], return_hydra_config=True)
    assert instantiate(cfg.hydra.launcher).params["cpus_per_task"] == 5  # as Hydra builds it for a sweep


def test_the_optuna_sweep_searches_lr_target_update_and_epsilon():
    cfg = hydra_config(["+sweep=optuna_dqn", "hydra/launcher=joblib"])
    assert cfg.sweeper._target_.endswith("OptunaSweeper") and cfg.sweeper.direction == "maximize"
    assert set(cfg.sweeper.params) == SEARCHED
    assert cfg.launcher._target_.endswith("JoblibLauncher")


@pytest.mark.slow
def test_an_optuna_search_through_submitit_maximises_the_returned_success_rate(tmp_path, monkeypatch):
    sweep = tmp_path / "optuna"
    args = ["-m", "+sweep=optuna_dqn", *TINY, "hydra.sweeper.n_trials=2", "hydra.sweeper.n_jobs=2",
            "hydra/launcher=submitit_local", "hydra.launcher.timeout_min=10", f"hydra.sweep.dir={sweep}",
            f"hydra.sweeper.storage=sqlite:///{tmp_path}/study.db", "hydra.sweeper.study_name=tiny"]  # fmt: skip
    monkeypatch.setattr(sys, "argv", ["train_dqn", *args])
    train_dqn_main()  # the sweeper in-process (no 5 s start-up), the trials in submitit's jobs
    stored = optuna.load_study(study_name="tiny", storage=f"sqlite:///{tmp_path}/study.db")
    assert [t.state.name for t in stored.trials] == ["COMPLETE", "COMPLETE"]  # a resumable, persistent study
    assert any((sweep / ".submitit").iterdir())
    results = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    assert set(results["best_params"]) == SEARCHED
    rates = [json.loads((sweep / job / "train.json").read_text())["eval"]["success_rate"] for job in ("0", "1")]
    assert results["best_value"] == max(rates)

    assert summarize_sweep([str(sweep)]) == 0
    summary = json.loads((sweep / "summary.json").read_text())
    assert len(summary["runs"]) == 2 and not summary["unfinished"]
    assert summary["sweep"]["launcher"] == "LocalLauncher" and summary["sweep"]["sweeper"] == "OptunaSweeper"
    assert summary["sweep"]["optuna"]["best_value"] == results["best_value"]
    assert "Optuna best: eval success" in (sweep / "summary.md").read_text()
