"""The evaluate command line: env overrides over the checkpoint's env, the table, refused overrides."""

from __future__ import annotations

import json
import subprocess
import sys


def evaluate(*args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "abn_torchrl.evaluate", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=300)


def test_real_appearance_override_and_table(tiny_dqn_run, tmp_path):
    result = evaluate(
        f"checkpoint={tiny_dqn_run / 'checkpoints' / 'dqn.pt'}",
        "trials=2",
        "env.appearance=real",
        f"hydra.run.dir={tmp_path}",
    )
    assert result.returncode == 0, result.stderr[-2000:]
    navigation = json.loads((tmp_path / "navigation.json").read_text())
    assert navigation["appearance"] == "real" and navigation["trials"] == 2 and navigation["input"] == "semantic"
    table = (tmp_path / "navigation.md").read_text()
    assert "Real proxy" in table and "| Semantic Segmentation |" in table
    assert list((tmp_path / "trajectories").glob("*_real_living_room_seed2000000_*.png"))


def test_overriding_what_the_network_reads_is_refused(tiny_dqn_run, tmp_path):
    result = evaluate(
        f"checkpoint={tiny_dqn_run / 'checkpoints' / 'dqn.pt'}",
        "trials=1",
        "env.input=depth",
        f"hydra.run.dir={tmp_path}",
    )
    assert result.returncode != 0
    assert "env.input is fixed by the checkpoint" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_missing_checkpoint_is_one_clear_error(tmp_path):
    result = evaluate(f"checkpoint={tmp_path / 'nothing.pt'}", f"hydra.run.dir={tmp_path}")
    assert result.returncode != 0 and "does not exist" in result.stderr and "Traceback" not in result.stderr
