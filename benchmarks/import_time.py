"""What a fresh Python process pays to import the package at two commits, side by side (a benchmark, not a test).

    python benchmarks/import_time.py --before REV [--after HEAD] [--repeats 9]
                                     [--modules abn_torchrl.envs abn_torchrl.train_dqn] [--out PATH]

Every collector worker is such a process: a spawned worker imports the entry point that started it
(``train_dqn``) and the env's modules before it renders a frame, and the test suite starts dozens of them.
Each commit is checked out into a temporary git worktree and imported with this checkout's virtual
environment (the worktree first on ``PYTHONPATH``); the runs alternate between the commits, so a change in
the machine's load hits both. Prints and writes the median seconds per module and commit, their ratio, and
which of the heavy optional libraries each import pulled in.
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
PROBE = """
import importlib, json, sys, time
started = time.perf_counter()
importlib.import_module(sys.argv[1])
print(json.dumps({"seconds": time.perf_counter() - started, "loaded": [m for m in sys.argv[2:] if m in sys.modules]}))
"""


def import_once(worktree: Path, module: str) -> dict:
    """Seconds to import ``module`` (after the interpreter's own start) in a new process, and what it loaded."""
    env = os.environ | {"PYTHONPATH": str(worktree), "PYTHONDONTWRITEBYTECODE": "1"}
    done = subprocess.run([sys.executable, "-c", PROBE, module, *HEAVY], cwd=worktree, env=env, capture_output=True,
                          text=True, check=True)  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="the earlier commit")
    parser.add_argument("--after", default="HEAD", help="the later commit (default HEAD)")
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--modules", nargs="+", default=["abn_torchrl.envs", "abn_torchrl.train_dqn"])
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "benchmarks" / "import_time.json")
    args = parser.parse_args()
    commits = {name: subprocess.run(["git", "rev-parse", "--short", rev], cwd=ROOT, check=True, capture_output=True,
                                    text=True).stdout.strip()
               for name, rev in (("before", args.before), ("after", args.after))}  # fmt: skip
    seconds = {(name, module): [] for name in commits for module in args.modules}
    loaded = {}
    with tempfile.TemporaryDirectory() as scratch:
        worktrees = {name: Path(scratch) / name for name in commits}
        for name, commit in commits.items():
            subprocess.run(["git", "worktree", "add", "--detach", "-f", str(worktrees[name]), commit], cwd=ROOT,
                           check=True, capture_output=True)  # fmt: skip
        try:
            for name in commits:  # one untimed import each: the first reads the files from disk
                for module in args.modules:
                    import_once(worktrees[name], module)
            for repeat in range(args.repeats):
                for module in args.modules:
                    for name in commits:
                        probe = import_once(worktrees[name], module)
                        seconds[name, module].append(probe["seconds"])
                        loaded[name, module] = probe["loaded"]
                print(f"[{repeat + 1}/{args.repeats}] " + ", ".join(
                    f"{name} {module} {seconds[name, module][-1]:.2f} s" for module in args.modules for name in commits
                ), flush=True)  # fmt: skip
        finally:
            for worktree in worktrees.values():
                subprocess.run(["git", "worktree", "remove", "--force", str(worktree)], cwd=ROOT, capture_output=True)
    machine = platform.node() or "unknown"
    rows = []
    lines = ["| module | commit | median s | / before | heavy libraries loaded |", "|---|---|---:|---:|---|"]
    for module in args.modules:
        first = statistics.median(seconds["before", module])
        for name, commit in commits.items():
            median = statistics.median(seconds[name, module])
            rows.append({"module": module, "commit": commit, "median_s": round(median, 3),
                         "over_before": round(median / first, 2), "loaded": loaded[name, module],
                         "seconds": [round(s, 3) for s in seconds[name, module]]})  # fmt: skip
            lines.append(f"| {module} | {commit} | {median:.2f} | {median / first:.2f} | "
                         f"{', '.join(loaded[name, module]) or '-'} |")  # fmt: skip
    print("\n".join(lines))
    print(f"\non {machine} ({os.cpu_count()} CPUs), {args.repeats} alternating repeats; {args.out}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"machine": machine, "cpus": os.cpu_count(), "repeats": args.repeats,
                                    "commits": commits, "rows": rows}, indent=1) + "\n")  # fmt: skip


if __name__ == "__main__":
    main()
