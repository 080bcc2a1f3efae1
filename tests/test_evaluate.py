"""The evaluate command line: env overrides over the checkpoint's env, the table, refused overrides."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from hydra import compose, initialize_config_dir

from abn_torchrl.config import CONF_DIR
from abn_torchrl.train_dqn import train

TINY_DQN = [
    "env.layout=[living_room]", "env.image_size=16", "env.max_steps=20", "env.planner_min_iterations=200",
    "model.channels=[8,16,16]", "model.hidden=32", "train.frames=64", "train.num_workers=1",
    "train.frames_per_batch=32", "train.batch_size=16", "train.learning_starts=32", "train.eval_episodes=1",
]  # fmt: skip


@pytest.fixture(scope="module")
def agent(tmp_path_factory):
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="train_dqn", overrides=TINY_DQN)
    run = tmp_path_factory.mktemp("agent")
    train(cfg, run)
    return run / "checkpoints" / "dqn.pt"


def evaluate(*args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "abn_torchrl.evaluate", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=300)


def test_real_appearance_override_and_table(agent, tmp_path):
    result = evaluate(f"checkpoint={agent}", "trials=2", "env.appearance=real", f"hydra.run.dir={tmp_path}")
    assert result.returncode == 0, result.stderr[-2000:]
    navigation = json.loads((tmp_path / "navigation.json").read_text())
    assert navigation["appearance"] == "real" and navigation["trials"] == 2 and navigation["input"] == "semantic"
    table = (tmp_path / "navigation.md").read_text()
    assert "Real proxy" in table and "| Semantic Segmentation |" in table
    assert list((tmp_path / "trajectories").glob("*_real_living_room_seed2000000_*.png"))


def test_overriding_what_the_network_reads_is_refused(agent, tmp_path):
    result = evaluate(f"checkpoint={agent}", "trials=1", "env.input=depth", f"hydra.run.dir={tmp_path}")
    assert result.returncode != 0
    assert "env.input is fixed by the checkpoint" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_missing_checkpoint_is_one_clear_error(tmp_path):
    result = evaluate(f"checkpoint={tmp_path / 'nothing.pt'}", f"hydra.run.dir={tmp_path}")
    assert result.returncode != 0 and "does not exist" in result.stderr and "Traceback" not in result.stderr
