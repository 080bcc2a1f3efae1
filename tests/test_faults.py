"""Faults: a training run killed with SIGKILL resumes to the same frame count with a gap-free loss curve;
a dead collector worker ends training with a checkpoint and one clear error, never a hang; interrupted
writes (a leftover temporary file, a truncated checkpoint, a cut CSV row) are refused or repaired."""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from abn_torchrl.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from abn_torchrl.record import trim_csv_scalars
from abn_torchrl.train_dqn import train

TINY = [
    "env.layout=[living_room]", "env.image_size=16", "env.max_steps=20", "env.planner_min_iterations=200",
    "model.channels=[8,16,16]", "model.hidden=32", "train.frames_per_batch=32", "train.batch_size=16",
    "train.learning_starts=32", "train.eval_episodes=1", "train.eval_every_frames=100000",
    "train.collector=multisync",  # in-process with one worker
]  # fmt: skip


def train_command(run: Path, *overrides: str) -> list[str]:
    return [sys.executable, "-m", "abn_torchrl.train_dqn", *TINY, *overrides, f"hydra.run.dir={run}"]


def wait_for(path: Path, process: subprocess.Popen, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while not path.is_file():
        assert process.poll() is None, process.communicate()[1][-2000:]
        assert time.monotonic() < deadline, f"no {path} after {timeout} s"
        time.sleep(0.05)


def children(pid: int) -> list[tuple[int, str]]:
    """(pid, command line) of the live child processes of ``pid``."""
    found = []
    for proc in Path("/proc").iterdir():
        try:
            ppid = int((proc / "stat").read_text().rsplit(")", 1)[1].split()[1])
            if proc.name.isdigit() and ppid == pid:
                found.append((int(proc.name), (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode()))
        except (OSError, ValueError, IndexError):
            continue
    return found


def loss_steps(run: Path) -> np.ndarray:
    return np.loadtxt(run / "logs" / "dqn" / "scalars" / "train_loss.csv", delimiter=",", ndmin=2)[:, 0]


@pytest.mark.slow
def test_a_run_killed_with_sigkill_resumes_to_the_same_frames_with_a_gap_free_loss_curve(compose_config, tmp_path):
    run, every, frames = tmp_path / "run", 128, 640
    overrides = [f"train.frames={frames}", "train.num_workers=1", f"train.checkpoint_every_frames={every}"]
    first = subprocess.Popen(train_command(run, *overrides), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             text=True, start_new_session=True)  # fmt: skip
    wait_for(run / "checkpoints" / "dqn.pt", first, timeout=300)
    os.killpg(first.pid, signal.SIGKILL)
    first.wait(timeout=30)
    assert first.returncode == -signal.SIGKILL
    killed_at = load_checkpoint(run, "dqn")["frames"]
    assert every <= killed_at < frames and not (run / "train.json").exists()

    train(compose_config("train_dqn", [*TINY, *overrides]), run)  # same folder: resumes (in-process: no 5 s start-up)
    assert load_checkpoint(run, "dqn")["frames"] == frames
    assert str(frames) in (run / "train.json").read_text()
    steps = loss_steps(run)
    assert steps.min() <= killed_at and steps.max() == frames
    assert (np.diff(steps) > 0).all(), "steps logged twice: the killed run's rows after its checkpoint stayed"
    assert np.diff(steps).max() <= every


@pytest.mark.slow
def test_a_dead_collector_worker_ends_training_with_a_checkpoint_and_a_clear_error(tmp_path):
    run = tmp_path / "run"
    command = train_command(run, "train.frames=100000", "train.num_workers=2", "train.checkpoint_every_frames=128")
    trainer = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(run / "checkpoints" / "dqn.pt", trainer, timeout=300)
        workers = [pid for pid, cmdline in children(trainer.pid) if "spawn_main" in cmdline]
        assert len(workers) == 2
        os.kill(workers[0], signal.SIGKILL)
        killed = time.monotonic()
        _, stderr = trainer.communicate(timeout=60)  # the bound: a hang fails here
    finally:
        if trainer.poll() is None:
            trainer.kill()
    assert time.monotonic() - killed < 60
    assert trainer.returncode == 1
    error = stderr.strip().splitlines()[-1]
    # the dead worker named (torchrl's "process failed: worker 0", or ours when another error surfaces
    # first); on a loaded machine torchrl may instead first fail closing the processes it still runs
    named = re.search(r"worker 0\b", error) or "Cannot close a process while it is still running" in error
    assert error.startswith("error: the collector failed") and named, error
    stopped_at = int(re.search(r"training stopped at (\d+) frames", error).group(1))
    assert load_checkpoint(run, "dqn")["frames"] == stopped_at >= 128


def test_a_leftover_temporary_file_and_a_truncated_checkpoint_are_refused(tmp_path):
    payload = {"kind": "dqn", "frames": 64}
    leftover = save_checkpoint(tmp_path / ".dqn.pt.k3x9a.tmp", payload)  # complete, but never renamed
    with pytest.raises(CheckpointError, match="temporary file of an interrupted write"):
        load_checkpoint(leftover, "dqn")
    truncated = save_checkpoint(tmp_path / "dqn.pt", payload)
    truncated.write_bytes(truncated.read_bytes()[: truncated.stat().st_size // 2])
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        load_checkpoint(truncated, "dqn")


def test_resume_refuses_a_truncated_checkpoint_and_ignores_a_leftover_temporary_file(compose_config, tiny_dqn_run,
                                                                                      tmp_path):  # fmt: skip
    cfg = compose_config("train_dqn", [*TINY, "train.frames=128", "train.num_workers=1"])
    run = shutil.copytree(tiny_dqn_run, tmp_path / "run")
    checkpoint = run / "checkpoints" / "dqn.pt"
    (run / "checkpoints" / ".dqn.pt.k3x9a.tmp").write_bytes(b"half a checkpoint")  # a kill during a write
    scalars = run / "logs" / "dqn" / "scalars"
    with open(scalars / "train_loss.csv", "a") as f:
        f.write("96,0.5\n128,0.")  # rows past the checkpoint (64 frames), the last one cut by a kill
    assert train(cfg, run)["frames"] == 128
    steps = loss_steps(run)
    assert (np.diff(steps) > 0).all() and steps.max() == 128

    checkpoint.write_bytes(checkpoint.read_bytes()[:1000])
    with pytest.raises(CheckpointError, match="not a readable checkpoint"):
        train(cfg, run)


def test_trim_keeps_complete_rows_up_to_the_checkpoint(tmp_path):
    scalars = tmp_path / "dqn" / "scalars"
    scalars.mkdir(parents=True)
    (scalars / "epsilon.csv").write_text("32,0.9\n64,0.8\n96,0.7\n128,0.")
    (scalars / "eval_spl.csv").write_text("64,0.5\n")
    trim_csv_scalars(tmp_path, 64)
    assert (scalars / "epsilon.csv").read_text() == "32,0.9\n64,0.8\n"
    assert (scalars / "eval_spl.csv").read_text() == "64,0.5\n"
    assert not list(scalars.glob(".*.tmp"))
