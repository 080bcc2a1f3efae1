"""What a fresh Python process pays before its first frame, at two commits side by side (a benchmark, not a test):
importing the package, and generating the procedural training homes.

    python benchmarks/process_start.py --before REV [--after HEAD] [--repeats 9]
                                       [--modules abn_torchrl.envs abn_torchrl.train_dqn] [--out PATH]

Every collector worker is such a process: a spawned worker imports the entry point that started it
(``train_dqn``) and the env's modules, and builds its env's homes (the default layouts include the
``procedural`` pool), before it renders a frame; every app does the same, and the test suite starts dozens
of such processes. Each commit is checked out into a temporary git worktree and run with this checkout's
virtual environment (the worktree first on ``PYTHONPATH``); the runs alternate between the commits, so a
change in the machine's load hits both. Prints and writes the median seconds per step and commit, their
ratio, and which of the heavy optional libraries each import pulled in.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("matplotlib", "scipy.stats", "scipy.ndimage", "scipy.sparse.csgraph", "sapien", "ompl", "torchrl")
POOL = "procedural pool"  # the step that generates conf/scene/procedural.yaml's homes, after the imports
PROBE = f"""
import importlib, json, sys, time
started = time.perf_counter()
if sys.argv[1] == {POOL!r}:
    from abn_torchrl.scene.homes import load_homes
    started = time.perf_counter()
    load_homes("procedural")
else:
    importlib.import_module(sys.argv[1])
print(json.dumps({{"seconds": time.perf_counter() - started, "loaded": [m for m in sys.argv[2:] if m in sys.modules]}}))
"""


def run_once(worktree: Path, step: str) -> dict:
    """Seconds of ``step`` (a module to import, or :data:`POOL`) in a new process, and what it had loaded."""
    env = os.environ | {"PYTHONPATH": str(worktree), "PYTHONDONTWRITEBYTECODE": "1"}
    done = subprocess.run([sys.executable, "-c", PROBE, step, *HEAVY], cwd=worktree, env=env, capture_output=True,
                          text=True, check=True)  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="the earlier commit")
    parser.add_argument("--after", default="HEAD", help="the later commit (default HEAD)")
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--modules", nargs="+", default=["abn_torchrl.envs", "abn_torchrl.train_dqn"])
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "benchmarks" / "process_start.json")
    args = parser.parse_args()
    commits = {name: subprocess.run(["git", "rev-parse", "--short", rev], cwd=ROOT, check=True, capture_output=True,
                                    text=True).stdout.strip()
               for name, rev in (("before", args.before), ("after", args.after))}  # fmt: skip
    steps = [*args.modules, POOL]
    seconds = {(name, step): [] for name in commits for step in steps}
    loaded = {}
    with tempfile.TemporaryDirectory() as scratch:
        worktrees = {name: Path(scratch) / name for name in commits}
        for name, commit in commits.items():
            subprocess.run(["git", "worktree", "add", "--detach", "-f", str(worktrees[name]), commit], cwd=ROOT,
                           check=True, capture_output=True)  # fmt: skip
        try:
            for name in commits:  # one untimed run each: the first reads the files from disk
                for step in steps:
                    run_once(worktrees[name], step)
            for repeat in range(args.repeats):
                for step in steps:
                    for name in commits:
                        probe = run_once(worktrees[name], step)
                        seconds[name, step].append(probe["seconds"])
                        loaded[name, step] = probe["loaded"]
                print(f"[{repeat + 1}/{args.repeats}] " + ", ".join(
                    f"{name} {step} {seconds[name, step][-1]:.2f} s" for step in steps for name in commits
                ), flush=True)  # fmt: skip
        finally:
            for worktree in worktrees.values():
                subprocess.run(["git", "worktree", "remove", "--force", str(worktree)], cwd=ROOT, capture_output=True)
    machine = platform.node() or "unknown"
    rows = []
    lines = ["| step | commit | median s | / before | heavy libraries loaded |", "|---|---|---:|---:|---|"]
    for step in steps:
        first = statistics.median(seconds["before", step])
        for name, commit in commits.items():
            median = statistics.median(seconds[name, step])
            rows.append({"step": step, "commit": commit, "median_s": round(median, 3),
                         "over_before": round(median / first, 2), "loaded": loaded[name, step],
                         "seconds": [round(s, 3) for s in seconds[name, step]]})  # fmt: skip
            lines.append(f"| {step} | {commit} | {median:.2f} | {median / first:.2f} | "
                         f"{', '.join(loaded[name, step]) or '-'} |")  # fmt: skip
    print("\n".join(lines))
    print(f"\non {machine} ({os.cpu_count()} CPUs), {args.repeats} alternating repeats; {args.out}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"machine": machine, "cpus": os.cpu_count(), "repeats": args.repeats,
                                    "commits": commits, "rows": rows}, indent=1) + "\n")  # fmt: skip


if __name__ == "__main__":
    main()
