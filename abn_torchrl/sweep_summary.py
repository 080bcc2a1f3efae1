"""``python -m abn_torchrl.sweep_summary DIR``: one table for a folder of training runs.

DIR is a train_dqn run folder or a Hydra multirun folder of any launcher or sweeper used here: the basic
and joblib launchers (one folder per job), submitit (the same, plus ``.submitit/`` with the scheduler's
logs) and Optuna (plus ``optimization_results.yaml``). Every ``train.json`` under DIR is a job; its
``.hydra/overrides.yaml`` names it (overrides shared by all jobs are listed once); a job folder without
``train.json`` is listed as unfinished. Writes ``DIR/summary.md`` (one row per job, the mean and spread
over seeds for each setting, the launcher, Optuna's best trial) and ``DIR/summary.json``, and prints the table.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

import yaml

from abn_torchrl.atomic import write_text_atomic


def job_dirs(sweep_dir: Path) -> list[Path]:
    """Every folder under ``sweep_dir`` (itself included) that Hydra ran a job in, outside ``.submitit/``."""
    found = sorted(path.parent.parent for path in sweep_dir.rglob(".hydra/overrides.yaml"))
    return [job for job in found if ".submitit" not in job.relative_to(sweep_dir).parts]


def overrides_of(job_dir: Path) -> list[str]:
    overrides_file = job_dir / ".hydra" / "overrides.yaml"
    overrides = yaml.safe_load(overrides_file.read_text()) if overrides_file.is_file() else []
    return [o for o in overrides or [] if not o.startswith("hydra.")]


def collect_runs(sweep_dir: Path) -> list[dict]:
    """One record per ``train.json`` under ``sweep_dir``."""
    runs = []
    for path in sorted(sweep_dir.rglob("train.json")):
        job_dir = path.parent
        result = json.loads(path.read_text())
        runs.append({
            "job": str(job_dir.relative_to(sweep_dir)) or ".", "overrides": overrides_of(job_dir),
            "frames": result["frames"], "wall_time_s": result["wall_time_s"],
            "success_rate": result["eval"]["success_rate"], "spl": result["eval"]["spl"],
            "collisions": result["eval"]["collisions"], "trials": result["eval"]["trials"],
        })  # fmt: skip
    return runs


def unfinished_jobs(sweep_dir: Path) -> list[dict]:
    """The jobs that started (Hydra wrote ``.hydra/``) but wrote no ``train.json``: failed, killed or running."""
    return [{"job": str(job.relative_to(sweep_dir)) or ".", "overrides": overrides_of(job)}
            for job in job_dirs(sweep_dir) if not (job / "train.json").is_file()]  # fmt: skip


def sweep_info(sweep_dir: Path) -> dict:
    """The launcher and sweeper of a multirun (from a job's ``.hydra/hydra.yaml``), Optuna's best trial if
    there is one, and whether submitit left its logs."""
    info = {}
    jobs = job_dirs(sweep_dir)
    hydra_cfg = yaml.safe_load((jobs[0] / ".hydra" / "hydra.yaml").read_text())["hydra"] if jobs else {}
    if hydra_cfg.get("mode") == "MULTIRUN":
        info["launcher"] = hydra_cfg["launcher"]["_target_"].rsplit(".", 1)[-1]
        info["sweeper"] = hydra_cfg["sweeper"]["_target_"].rsplit(".", 1)[-1]
    optuna = sweep_dir / "optimization_results.yaml"
    if optuna.is_file():
        results = yaml.safe_load(optuna.read_text())
        info["optuna"] = {"best_value": results["best_value"], "best_params": results["best_params"]}
    info["submitit_logs"] = (sweep_dir / ".submitit").is_dir()
    return info


def summary_table(runs: list[dict], unfinished: list[dict] | None = None, info: dict | None = None) -> str:
    """Per-job rows and per-setting aggregates; overrides shared by every job are listed once."""
    info = info or {}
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
    if "launcher" in info:
        lines += ["", f"Launcher: {info['launcher']}; sweeper: {info['sweeper']}"]
    if "optuna" in info:
        params = " ".join(f"{k}={v}" for k, v in sorted(info["optuna"]["best_params"].items()))
        lines += ["", f"Optuna best: eval success {info['optuna']['best_value']:.2f} with {params}"]
    if unfinished:
        where = " (scheduler logs in .submitit/)" if info.get("submitit_logs") else ""
        lines += ["", f"Unfinished jobs, no train.json{where}:"]
        lines += [f"- {job['job']}: {' '.join(job['overrides']) or '-'}" for job in unfinished]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir", type=Path)
    args = parser.parse_args(argv)
    if not args.sweep_dir.is_dir():
        parser.error(f"{args.sweep_dir} is not a folder")
    runs, unfinished, info = collect_runs(args.sweep_dir), unfinished_jobs(args.sweep_dir), sweep_info(args.sweep_dir)
    if not runs:
        parser.error(f"no train.json under {args.sweep_dir} ({len(unfinished)} unfinished jobs): "
                     "is it a train_dqn run or multirun folder?")  # fmt: skip
    table = summary_table(runs, unfinished, info)
    write_text_atomic(args.sweep_dir / "summary.md", table)
    summary = {"sweep": info, "runs": runs, "unfinished": unfinished}
    write_text_atomic(args.sweep_dir / "summary.json", json.dumps(summary, indent=2))
    print(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
