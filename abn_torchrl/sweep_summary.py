"""``python -m abn_torchrl.sweep_summary DIR``: one table for a folder of training runs (a Hydra multirun).

Every ``train.json`` under DIR is a job; its ``.hydra/overrides.yaml`` names it (overrides shared by
all jobs are listed once). Writes ``DIR/summary.md`` (one row per job, then the mean and spread over
seeds for each setting) and
``DIR/summary.json``, and prints the table.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

import yaml

from abn_torchrl.checkpoint import write_text_atomic


def collect_runs(sweep_dir: Path) -> list[dict]:
    """One record per ``train.json`` under ``sweep_dir``."""
    runs = []
    for path in sorted(sweep_dir.rglob("train.json")):
        job_dir = path.parent
        overrides_file = job_dir / ".hydra" / "overrides.yaml"
        overrides = yaml.safe_load(overrides_file.read_text()) if overrides_file.is_file() else []
        result = json.loads(path.read_text())
        runs.append({
            "job": str(job_dir.relative_to(sweep_dir)) or ".",
            "overrides": [o for o in overrides or [] if not o.startswith("hydra.")],
            "frames": result["frames"], "wall_time_s": result["wall_time_s"],
            "success_rate": result["eval"]["success_rate"], "spl": result["eval"]["spl"],
            "collisions": result["eval"]["collisions"], "trials": result["eval"]["trials"],
        })  # fmt: skip
    return runs


def summary_table(runs: list[dict]) -> str:
    """Per-job rows and per-setting aggregates; overrides shared by every job are listed once."""
    common = set.intersection(*(set(r["overrides"]) for r in runs))
    runs = [{**r, "overrides": [o for o in r["overrides"] if o not in common]} for r in runs]
    lines = [
        f"Common overrides: {' '.join(sorted(common)) or '-'}",
        "",
        "| job | overrides | frames | wall time [min] | eval success | SPL | collisions |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in runs:
        overrides = " ".join(r["overrides"]) or "-"
        lines.append(f"| {r['job']} | {overrides} | {r['frames']} | {r['wall_time_s'] / 60:.1f} | "
                     f"{r['success_rate']:.2f} ({r['trials']}) | {r['spl']:.2f} | {r['collisions']} |")  # fmt: skip
    groups: dict[str, list[dict]] = {}
    for r in runs:
        groups.setdefault(" ".join(o for o in r["overrides"] if not o.startswith("seed=")) or "-", []).append(r)
    lines += [
        "",
        "| setting (over seeds) | runs | eval success mean | min | max | SPL mean |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for setting, members in groups.items():
        rates = [m["success_rate"] for m in members]
        spl = statistics.mean(m["spl"] for m in members)
        lines.append(f"| {setting} | {len(members)} | {statistics.mean(rates):.2f} | {min(rates):.2f} | "
                     f"{max(rates):.2f} | {spl:.2f} |")  # fmt: skip
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir", type=Path)
    args = parser.parse_args(argv)
    if not args.sweep_dir.is_dir():
        parser.error(f"{args.sweep_dir} is not a folder")
    runs = collect_runs(args.sweep_dir)
    if not runs:
        parser.error(f"no train.json under {args.sweep_dir}: is it a train_dqn run or multirun folder?")
    table = summary_table(runs)
    write_text_atomic(args.sweep_dir / "summary.md", table)
    write_text_atomic(args.sweep_dir / "summary.json", json.dumps(runs, indent=2))
    print(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
