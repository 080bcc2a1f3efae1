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
from abn_torchrl.envs.factory import action_history, frame_stack

KEPT = ("kind", "loss", "config", "frames", "updates", "wall_time_s")


def describe_inputs(env: dict) -> str:
    """What the network reads, for the card: input, image size, camera, memory and layouts."""
    actions, frames = action_history(env), frame_stack(env)
    memory = [f"last {actions} action{'s' if actions > 1 else ''}"] if actions else []
    memory += [f"{frames}-frame stack"] if frames > 1 else []
    return (f"`{env['input']}` ({env['image_size']} px, {env['camera_fov_deg']:g} deg camera"
            f"{''.join(', ' + m for m in memory)}), trained on layouts {', '.join(env['layout'])}")  # fmt: skip


def evaluation_lines(evaluation: list[dict]) -> list[str]:
    """One card line per evaluated column (rows of ``navigation.json``)."""
    lines = []
    for row in evaluation:
        where = f"{row['column']} homes ({', '.join(row['layouts'])})" if "column" in row else "evaluation"
        clutter = f" ({row['clutter_collisions']} with clutter)" if "clutter_collisions" in row else ""
        reliance = row.get("camera_reliance")
        relies = (f", camera reliance {reliance['share']:.2f} ({reliance['changed']} of {reliance['states']} states)"
                  if reliance else "")  # fmt: skip
        lines.append(f"- {where}, {row['trials']} held-out trials: {row['successes']}/{row['trials']} successes, mean "
                     f"final distance {row['mean_final_distance_m']:.2f} m, {row['collisions']} collisions{clutter}, "
                     f"SPL {row['spl']:.2f}{relies}")  # fmt: skip
    return lines


def export_agent(run: Path, destination: Path, evaluation: list[dict], command: str) -> tuple[Path, Path]:
    """Write the agent (networks and config of the run's checkpoint) and its model card; ``evaluation`` is
    evaluate's ``navigation.json`` rows of this agent."""
    state = load_checkpoint(run, "dqn")
    save_checkpoint(destination, {key: state[key] for key in KEPT})
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    env, train = state["config"]["env"], state["config"]["train"]
    card = destination.with_suffix(".md")
    write_text_atomic(
        card,
        "\n".join([
            f"# {destination.stem}\n",
            f"DQN for input {describe_inputs(env)}.\n",
            f"- command: `{command}`",
            f"- code: commit `{commit}`",
            f"- frames: {state['frames']} ({state['updates']} optimiser steps, "
            f"{train['num_workers']} collector workers)",
            f"- wall time: {state['wall_time_s'] / 60:.1f} min on the 2-CPU machine",
            *evaluation_lines(evaluation),
            f'- load: `abn_torchrl.agents.load_dqn("{destination}")`\n',
        ]),
    )  # fmt: skip
    return destination, card


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=Path, help="a train_dqn run folder or its checkpoint")
    parser.add_argument("--name", required=True, help="file stem under checkpoints/, e.g. dqn_semantic")
    parser.add_argument("--evaluation", type=Path, required=True,
                        help="navigation.json of python -m abn_torchrl.evaluate checkpoint=RUN")  # fmt: skip
    parser.add_argument("--command", required=True, help="the training command, for the model card")
    parser.add_argument("--out-dir", type=Path, default=Path("checkpoints"))
    args = parser.parse_args(argv)
    rows = json.loads(args.evaluation.read_text())
    evaluation = [row for row in rows if row.get("checkpoint")]  # the agent's rows, not the baselines'
    if len({row["checkpoint"] for row in evaluation}) != 1:
        parser.error(f"--evaluation {args.evaluation} must hold the rows of one checkpoint (python -m "
                     "abn_torchrl.evaluate checkpoint=RUN baselines=[]), got "
                     f"{sorted({row['checkpoint'] for row in evaluation})}")  # fmt: skip
    for path in export_agent(args.run, args.out_dir / f"{args.name}.pt", evaluation, args.command):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
