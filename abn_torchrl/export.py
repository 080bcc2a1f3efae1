"""``python -m abn_torchrl.export RUN --name dqn_semantic --evaluation navigation.json --command "..."``

Turns a training run's checkpoint into a small committed agent under ``checkpoints/``: the networks
and config without the optimiser state, plus a model card (command, commit, frames, wall time,
evaluation result).
"""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import load_checkpoint, save_checkpoint

KEPT = ("kind", "loss", "config", "frames", "updates", "wall_time_s")


def export_agent(run: Path, destination: Path, evaluation: dict, command: str) -> tuple[Path, Path]:
    state = load_checkpoint(run, "dqn")
    save_checkpoint(destination, {key: state[key] for key in KEPT})
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    env, train = state["config"]["env"], state["config"]["train"]
    card = destination.with_suffix(".md")
    write_text_atomic(
        card,
        f"# {destination.stem}\n\n"
        f"DQN for input `{env['input']}` ({env['image_size']} px, layouts {', '.join(env['layout'])}).\n\n"
        f"- command: `{command}`\n- code: commit `{commit}`\n"
        f"- frames: {state['frames']} ({state['updates']} optimiser steps, {train['num_workers']} collector workers)\n"
        f"- wall time: {state['wall_time_s'] / 60:.1f} min on the 2-CPU machine\n"
        f"- evaluation ({evaluation['trials']} held-out trials, seeds from the evaluate config): "
        f"{evaluation['successes']}/{evaluation['trials']} successes, mean final distance "
        f"{evaluation['mean_final_distance_m']:.2f} m, {evaluation['collisions']} collisions, "
        f"SPL {evaluation['spl']:.2f}\n"
        f'- load: `abn_torchrl.agents.load_dqn("{destination}")`\n',
    )
    return destination, card


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=Path, help="a train_dqn run folder or its checkpoint")
    parser.add_argument("--name", required=True, help="file stem under checkpoints/, e.g. dqn_semantic")
    parser.add_argument("--evaluation", type=Path, required=True, help="navigation.json of this agent")
    parser.add_argument("--command", required=True, help="the training command, for the model card")
    parser.add_argument("--out-dir", type=Path, default=Path("checkpoints"))
    args = parser.parse_args(argv)
    evaluation = json.loads(args.evaluation.read_text())
    for path in export_agent(args.run, args.out_dir / f"{args.name}.pt", evaluation, args.command):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
