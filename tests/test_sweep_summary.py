"""A real Hydra multirun of train_dqn (one folder per job) summarised into one table."""

from __future__ import annotations

import subprocess
import sys

import pytest

from abn_torchrl.sweep_summary import collect_runs, main


@pytest.mark.slow
def test_multirun_jobs_get_their_own_folders_and_one_summary(tmp_path):
    sweep = tmp_path / "sweep"
    command = [
        sys.executable, "-m", "abn_torchrl.train_dqn", "-m", "env.input=rgb,depth", "seed=0",
        "env.layout=[empty_room]", "env.image_size=16", "env.max_steps=20", "model.channels=[8,8,8]", "model.hidden=16",
        "train.frames=64", "train.num_workers=1", "train.frames_per_batch=32", "train.batch_size=16",
        "train.learning_starts=32", "train.eval_episodes=1", f"hydra.sweep.dir={sweep}",
    ]  # fmt: skip
    subprocess.run(command, check=True, capture_output=True, timeout=300)
    runs = collect_runs(sweep)
    assert len(runs) == 2 and len({r["job"] for r in runs}) == 2
    assert all("seed=0" in r["overrides"] for r in runs)
    assert main([str(sweep)]) == 0
    table = (sweep / "summary.md").read_text()
    assert table.startswith("Common overrides: ") and "seed=0" in table.splitlines()[0]
    rows = [line for line in table.splitlines() if line.startswith("| ") and "env.input=" in line]
    assert sorted(row.split("|")[2].strip() for row in rows[:2]) == ["env.input=depth", "env.input=rgb"]


def test_a_folder_without_runs_is_a_clear_error(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main([str(tmp_path)])
    assert "no train.json" in capsys.readouterr().err
