"""The test suite's wall time at two commits, on this machine in one sitting (a benchmark, not a test).

    python benchmarks/test_suite_time.py --before d385966 [--after HEAD] [--repeats 1] [--workers 0 auto]
                                         [--before-workers 0] [--after-workers auto] [--out PATH]

Each commit is checked out into a temporary git worktree and its own ``pytest`` runs there with this
checkout's virtual environment (the worktree first on ``PYTHONPATH``, so its package and ``conf/`` are
the ones tested). With ``--workers`` each commit runs once per pytest-xdist setting (``0``: in one
process; ``auto``: one per core, what ``make test`` does); ``--before-workers`` / ``--after-workers`` give
one commit its own setting (each as its ``make test`` ran). The runs alternate when repeated, so a
change in the machine's load hits them all.
Prints and writes the tests run, pytest's reported time, the wall time, their medians and the ratio,
and the 15 slowest tests of each commit's last run.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUMMARY = re.compile(r"(?P<counts>\d+ (?:passed|failed)[^\n]*?) in (?P<seconds>[\d.]+)s")


def run_suite(commit: str, worktree: Path, workers: str) -> dict:
    """One pytest run of the whole suite at ``commit`` with ``-n workers``: counts, pytest's seconds, wall
    seconds, slowest tests."""
    env = os.environ | {"PYTHONPATH": str(worktree), "PYTHONDONTWRITEBYTECODE": "1"}
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--durations=15",
                           "-n", workers],
                          cwd=worktree, env=env, capture_output=True, text=True)  # fmt: skip
    wall = time.perf_counter() - started
    summary = SUMMARY.findall(done.stdout)
    if not summary:
        raise SystemExit(
            f"{commit}: no pytest summary (exit {done.returncode}):\n{done.stdout[-2000:]}{done.stderr[-2000:]}"
        )
    counts, seconds = summary[-1]
    slowest = [line.strip() for line in done.stdout.splitlines() if re.match(r"^\d+\.\d+s (call|setup|teardown)", line)]
    return {"counts": counts, "pytest_s": float(seconds), "wall_s": round(wall, 1), "exit": done.returncode,
            "slowest": slowest}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="the earlier commit")
    parser.add_argument("--after", default="HEAD", help="the later commit (default HEAD)")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--workers", nargs="+", default=["0"], help="pytest-xdist -n values to run each commit with")
    parser.add_argument("--before-workers", nargs="+", help="-n values for the earlier commit (default: --workers)")
    parser.add_argument("--after-workers", nargs="+", help="-n values for the later commit (default: --workers)")
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "benchmarks" / "test_suite_time.json")
    args = parser.parse_args()
    commits = {"before": args.before, "after": args.after}
    workers_of = {"before": args.before_workers or args.workers, "after": args.after_workers or args.workers}
    setups = {f"{name}, -n {workers}": (name, workers) for name in commits for workers in workers_of[name]}
    runs: dict[str, list[dict]] = {setup: [] for setup in setups}
    with tempfile.TemporaryDirectory() as scratch:
        worktrees = {}
        for name, commit in commits.items():
            worktrees[name] = Path(scratch) / name
            subprocess.run(["git", "worktree", "add", "--detach", "-f", str(worktrees[name]), commit], cwd=ROOT,
                           check=True, capture_output=True)  # fmt: skip
        try:
            for repeat in range(args.repeats):
                for setup, (name, workers) in setups.items():
                    runs[setup].append(run_suite(commits[name], worktrees[name], workers))
                    last = runs[setup][-1]
                    print(f"[{repeat + 1}/{args.repeats}] {setup} ({commits[name]}): {last['counts']} in "
                          f"{last['pytest_s']:.0f} s (wall {last['wall_s']:.0f} s)", flush=True)  # fmt: skip
        finally:
            for path in worktrees.values():
                subprocess.run(["git", "worktree", "remove", "--force", str(path)], cwd=ROOT, capture_output=True)
    medians = {setup: statistics.median(r["pytest_s"] for r in rs) for setup, rs in runs.items()}
    baseline = next(iter(medians.values()))  # the before commit with the first --workers value
    result = {
        "machine": platform.node(), "cpus": os.cpu_count(), "commits": commits, "runs": runs,
        "median_pytest_s": medians, "over_first": {setup: round(m / baseline, 3) for setup, m in medians.items()},
    }  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2))
    print(f"\n| setup | commit | tests | pytest median [s] | / {next(iter(setups))} |\n|---|---|---|---:|---:|")
    for setup, (name, _) in setups.items():
        print(f"| {setup} | {commits[name]} | {runs[setup][-1]['counts']} | {medians[setup]:.0f} | "
              f"{result['over_first'][setup]:.2f} |")  # fmt: skip
    print(f"\non {result['machine']} ({result['cpus']} CPUs); {args.out}")


if __name__ == "__main__":
    main()
