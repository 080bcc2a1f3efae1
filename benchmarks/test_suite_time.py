"""The test suite's wall time at two commits, on this machine in one sitting (a benchmark, not a test).

    python benchmarks/test_suite_time.py --before d385966 [--after HEAD] [--repeats 1] [--out PATH]

Each commit is checked out into a temporary git worktree and its own ``pytest`` runs there with this
checkout's virtual environment (the worktree first on ``PYTHONPATH``, so its package and ``conf/`` are
the ones tested). The commits alternate when repeated, so a change in the machine's load hits both.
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


def run_suite(commit: str, worktree: Path) -> dict:
    """One pytest run of the whole suite at ``commit``: counts, pytest's seconds, wall seconds, slowest tests."""
    env = os.environ | {"PYTHONPATH": str(worktree), "PYTHONDONTWRITEBYTECODE": "1"}
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--durations=15"],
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
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "benchmarks" / "test_suite_time.json")
    args = parser.parse_args()
    commits = {"before": args.before, "after": args.after}
    runs: dict[str, list[dict]] = {name: [] for name in commits}
    with tempfile.TemporaryDirectory() as scratch:
        worktrees = {}
        for name, commit in commits.items():
            worktrees[name] = Path(scratch) / name
            subprocess.run(["git", "worktree", "add", "--detach", "-f", str(worktrees[name]), commit], cwd=ROOT,
                           check=True, capture_output=True)  # fmt: skip
        try:
            for repeat in range(args.repeats):
                for name in commits:
                    runs[name].append(run_suite(commits[name], worktrees[name]))
                    last = runs[name][-1]
                    print(f"[{repeat + 1}/{args.repeats}] {name} {commits[name]}: {last['counts']} in "
                          f"{last['pytest_s']:.0f} s (wall {last['wall_s']:.0f} s)", flush=True)  # fmt: skip
        finally:
            for path in worktrees.values():
                subprocess.run(["git", "worktree", "remove", "--force", str(path)], cwd=ROOT, capture_output=True)
    medians = {name: statistics.median(r["pytest_s"] for r in rs) for name, rs in runs.items()}
    result = {
        "machine": platform.node(), "cpus": os.cpu_count(), "commits": commits, "runs": runs,
        "median_pytest_s": medians, "after_over_before": round(medians["after"] / medians["before"], 3),
    }  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2))
    print("\n| commit | tests | pytest median [s] |\n|---|---|---:|")
    for name, commit in commits.items():
        print(f"| {name} {commit} | {runs[name][-1]['counts']} | {medians[name]:.0f} |")
    ratio = result["after_over_before"]
    print(f"\nafter / before: {ratio:.2f} on {result['machine']} ({result['cpus']} CPUs); {args.out}")


if __name__ == "__main__":
    main()
