"""A real Hydra multirun of train_dqn with the joblib launcher (2 jobs at once, one folder per job)
summarised into one table."""

from __future__ import annotations

import sys

import pytest

from abn_torchrl.sweep_summary import collect_runs, main
from abn_torchrl.train_dqn import main as train_dqn_main

TINY = [
    "env.layout=[empty_room]", "env.image_size=16", "env.max_steps=20", "model.channels=[8,8,8]", "model.hidden=16",
    "train.frames=64", "train.num_workers=1", "train.collector=multisync", "train.frames_per_batch=32",
    "train.batch_size=16", "train.learning_starts=32", "train.eval_episodes=1",
]  # fmt: skip


@pytest.mark.slow
def test_a_joblib_multirun_runs_jobs_in_parallel_in_their_own_folders_and_one_summary(tmp_path, monkeypatch):
    sweep = tmp_path / "sweep"
    args = ["-m", "env.input=rgb,depth", "seed=0", *TINY, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2",
            f"hydra.sweep.dir={sweep}"]  # fmt: skip
    monkeypatch.setattr(sys, "argv", ["train_dqn", *args])
    train_dqn_main()  # the sweep in-process (the command line without a 5 s start-up), its jobs in joblib's workers
    runs = collect_runs(sweep)
    assert len(runs) == 2 and len({r["job"] for r in runs}) == 2
    assert all("seed=0" in r["overrides"] for r in runs)
    jobs = [sweep / r["job"] for r in runs]
    started = [(job / ".hydra" / "config.yaml").stat().st_mtime for job in jobs]
    ended = [(job / "train.json").stat().st_mtime for job in jobs]
    assert max(started) < min(ended), "the two jobs did not run at the same time"
    assert main([str(sweep)]) == 0
    table = (sweep / "summary.md").read_text()
    assert table.startswith("Common overrides: ") and "seed=0" in table.splitlines()[0]
    rows = [line for line in table.splitlines() if line.startswith("| ") and "env.input=" in line]
    assert sorted(row.split("|")[2].strip() for row in rows[:2]) == ["env.input=depth", "env.input=rgb"]
    assert "Launcher: JoblibLauncher; sweeper: BasicSweeper" in table


def test_a_folder_without_runs_is_a_clear_error(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main([str(tmp_path)])
    assert "no train.json" in capsys.readouterr().err
