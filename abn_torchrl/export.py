"""``python -m abn_torchrl.export RUN --name dqn_semantic --evaluation navigation.json [...] --command "..."``

Turns a training run's checkpoint into a small committed agent under ``checkpoints/``: the networks
and config without the optimiser state, plus a model card (command, commit, frames, wall time,
evaluation result per column) and, with ``--branch DISTILL_RUN``, its attention branch.
"""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.checkpoint import CheckpointError, checkpoint_path, load_checkpoint, save_checkpoint
from abn_torchrl.envs.factory import action_history, frame_stack

KEPT = ("kind", "loss", "config", "frames", "updates", "wall_time_s")


def describe_inputs(env: dict) -> str:
    """What the network reads, for the card: input, image size, camera, memory and layouts."""
    actions, frames, ahead = action_history(env), frame_stack(env), env.get("subgoal_lookahead", 0)
    memory = [f"the {ahead} sub-goal{'s' * (ahead > 1)} after the current one"] if ahead else []
    memory += ["last action"] if actions == 1 else [f"last {actions} actions"] if actions else []
    memory += [f"{frames}-frame stack"] if frames > 1 else []
    stall = env.get("stall_meter", 0)
    memory += [f"a stall meter of {stall} steps"] if stall else []
    bins, blind = env.get("obstacle_memory", 0), env["input"] == "blind"
    mapped = f" of the planner's map{' alone' if blind else ' and the views'}" if env.get("obstacle_memory_map") else ""
    memory += [f"a {bins}-bin obstacle memory of {env['obstacle_memory_range']:g} m{mapped}"] if bins else []
    size = env["image_size"]
    image = f"a constant {size} px image" if blind else f"{size} px, {env['camera_fov_deg']:g} deg camera"
    inputs = "".join(", " + m for m in memory)
    return f"`{env['input']}` ({image}{inputs}), trained on layouts {', '.join(env['layout'])}"


def describe_training(state: dict) -> list[str]:
    """The card's lines on how a ``dqn`` checkpoint was trained: frames, updates, workers, episode rules, time."""
    train = state["config"]["train"]
    lines = [f"- frames: {state['frames']} ({state['updates']} optimiser steps, {train['num_workers']} collector "
             "workers)"]  # fmt: skip
    if train.get("init_from"):
        lines += [f"- fine-tuned: started from the network of `{train['init_from']}` (`train.init_from`); the frames "
                  "above are this run's alone"]  # fmt: skip
    env = state["config"].get("env", {})
    if env.get("clutter", {}).get("walkers"):
        lines += [f"- walkers crossing the planned path in every training episode: {env['clutter']['walkers']} "
                  "(`env.clutter.walkers`)"]  # fmt: skip
    if env.get("collision_margin"):
        lines += [f"- training crashes {100 * env['collision_margin']:g} cm before contact (`env.collision_margin`; "
                  "evaluated at the true radius)"]  # fmt: skip
    if env.get("replay_failed"):
        lines += [f"- a training reset replayed a failed episode with probability {env['replay_failed']:g} "
                  "(`env.replay_failed`)"]  # fmt: skip
    proximity = env.get("rewards", {}).get("proximity")
    if proximity:
        lines += [f"- proximity reward {proximity:g} x (1 - gap / {env['rewards']['proximity_m']:g} m) "
                  "(`env.rewards.proximity`)"]  # fmt: skip
    if train.get("stall_limit"):
        lines += [f"- training episodes ended after {train['stall_limit']} steps within 0.5 m, reward "
                  f"{train['stall_penalty']:g} (`train.stall_limit`)"]  # fmt: skip
    demos = train.get("demos", {})
    if demos.get("frames"):
        teacher = demos.get("teacher", "oracle")  # the only teacher before train.demos.teacher
        lines += [f"- DQfD: {demos['frames']} {teacher} steps as demonstrations, {demos['ratio']:g} of every batch, "
                  f"large margin {demos['margin']:g} x {demos['weight']:g}, {demos['pretrain_updates']} pre-training "
                  "updates (`train.demos`)"]  # fmt: skip
    labels = train.get("teacher_labels", {})
    if labels.get("weight"):
        anneal = f", falling linearly to 0 at {labels['anneal_frames']} frames" if labels.get("anneal_frames") else ""
        tolerance = labels.get("forward_tolerance_m", 0.0)
        drives_on = f", driving on within {tolerance:g} m of the best heading" if tolerance else ""
        lines += [f"- the geodesic teacher's action on every replayed state{drives_on}, large margin "
                  f"{labels['margin']:g} x {labels['weight']:g}{anneal} (`train.teacher_labels`)"]  # fmt: skip
    if not train.get("td_weight", 1.0):
        lines += ["- no TD loss (`train.td_weight=0`): the teacher's labels alone trained it (pure DAgger)"]
    model = state["config"].get("model", {})
    if model.get("dueling"):
        lines += ["- dueling head: Q = V + A - mean(A) from value and advantage streams (`model.dueling`)"]
    recurrent = model.get("recurrent_hidden", 0)
    if recurrent:
        lines += [f"- recurrent: a GRU of {recurrent} units (`model.recurrent_hidden`), trained on replayed sequences "
                  f"of {train['sequence_length']} steps from their stored hidden state, the first "
                  f"{train['sequence_warmup']} without loss"]  # fmt: skip
    elif train.get("sequence_replay"):
        lines += [f"- one frame trained on replayed sequences of {train['sequence_length']} consecutive steps, the "
                  f"first {train['sequence_warmup']} without loss (`train.sequence_replay`, the recurrent recipe's "
                  "batches without its GRU)"]  # fmt: skip
    if train.get("image_shift"):
        lines += [f"- DrQ: replayed images shifted by up to {train['image_shift']} px (`train.image_shift`)"]
    return [*lines, f"- wall time: {state['wall_time_s'] / 60:.1f} min on the 2-CPU machine"]


def run_lines(run: str | Path, state: dict) -> list[str]:
    """The card's line on the whole training run, from the ``train.json`` of a train_dqn run folder whose
    ``checkpoints/`` holds the exported checkpoint, when the run went on past these weights (its selection chose
    earlier ones): frames and time of both are then not the same."""
    path = checkpoint_path(run, "dqn").resolve()
    summary = path.parent.parent / "train.json"
    if path.parent.name != "checkpoints" or not summary.is_file():
        return []
    whole = json.loads(summary.read_text())
    if whole["frames"] == state["frames"]:
        return []
    return [f"- the whole run: {whole['frames']} frames in {whole['wall_time_s'] / 60:.1f} min (`train.json`); these "
            f"weights are its checkpoint at {state['frames']} frames"]  # fmt: skip


def evaluation_lines(evaluation: list[dict], baseline: bool = False) -> list[str]:
    """One card line per evaluated column (rows of ``navigation.json``); a ``baseline`` line names its agent."""
    lines = []
    for row in evaluation:
        where = f"{row['column']} homes ({', '.join(row['layouts'])})" if "column" in row else "evaluation"
        where = f"baseline `{row['agent']}`, {where}" if baseline else where
        walkers = row.get("walkers", 0)  # rows written before the key: none
        where += f", {walkers} {'walker' if walkers == 1 else 'walkers'} crossing the path" if walkers else ""
        clutter = f" ({row['clutter_collisions']} with clutter)" if "clutter_collisions" in row else ""
        reliance = row.get("camera_reliance")
        relies = (f", camera reliance {reliance['share']:.2f} ({reliance['changed']} of {reliance['states']} states)"
                  if reliance else "")  # fmt: skip
        lines.append(f"- {where}, {row['trials']} held-out trials: {row['successes']}/{row['trials']} successes, mean "
                     f"final distance {row['mean_final_distance_m']:.2f} m, {row['collisions']} collisions{clutter}, "
                     f"SPL {row['spl']:.2f}{relies}")  # fmt: skip
    return lines


def is_agent_row(row: dict, run: str | Path) -> bool:
    """Whether a ``navigation.json`` row evaluated the checkpoint of ``run`` (a file or a run folder)."""
    return bool(row.get("checkpoint")) and same_agent(row["checkpoint"], run)


def agent_rows(navigation: dict | list[dict], run: str | Path) -> list[dict]:
    """The rows of one ``navigation.json`` (one result or a list) that evaluated the checkpoint of ``run``,
    not another agent's or a baseline's."""
    return [row for row in as_rows(navigation) if is_agent_row(row, run)]


def baseline_rows(navigation: dict | list[dict], run: str | Path) -> list[dict]:
    """The rows of one ``navigation.json`` that evaluated an agent without the camera (input ``blind``: the
    scripted follower, the blind DQN) other than ``run``, for the card's comparison lines."""
    return [row for row in as_rows(navigation) if row.get("input") == "blind" and not is_agent_row(row, run)]


def as_rows(navigation: dict | list[dict]) -> list[dict]:
    """``navigation.json``'s rows: evaluate writes a lone result as one object."""
    return [navigation] if isinstance(navigation, dict) else navigation


def same_agent(a: str | Path, b: str | Path) -> bool:
    """Whether two checkpoint arguments (files or run folders) name the same DQN checkpoint file."""
    return checkpoint_path(a, "dqn").resolve() == checkpoint_path(b, "dqn").resolve()


def distilled_branch(distill_run: Path, run: Path) -> tuple[dict, dict]:
    """The attention-branch checkpoint of a distill run on the checkpoint of ``run``, and its validation."""
    state = load_checkpoint(distill_run, "attention_branch")
    if not same_agent(state["dqn_checkpoint"], run):
        raise CheckpointError(f"the branch of {distill_run} was distilled on {state['dqn_checkpoint']}, not on {run}")
    return state, json.loads((Path(distill_run) / "distill.json").read_text())["validation"]


def export_agent(run: Path, destination: Path, evaluation: list[dict], command: str,
                 branch: Path | None = None, baselines: list[dict] = ()) -> tuple[Path, ...]:  # fmt: skip
    """Write the agent (networks and config of the run's checkpoint) and its model card; ``evaluation`` is
    evaluate's ``navigation.json`` rows of this agent, ``baselines`` rows of agents without the camera on the
    same trials (the card lists them after its own). With ``branch`` (a distill run on it), its attention
    branch goes beside it as ``attention_<name without dqn_>.pt``, pointing at the exported agent. Every
    input is checked before the first file is written."""
    state = load_checkpoint(run, "dqn")
    branch_state, validation = distilled_branch(branch, run) if branch is not None else (None, None)
    save_checkpoint(destination, {key: state[key] for key in KEPT})
    written, branch_lines = (destination,), []
    if branch_state is not None:
        branch_path = destination.with_name(f"attention_{destination.stem.removeprefix('dqn_')}.pt")
        save_checkpoint(branch_path, {**branch_state, "dqn_checkpoint": str(destination)})
        written += (branch_path,)
        temperature = branch_state.get("config", {}).get("distill", {}).get("temperature", 0.0)
        labels = f", trained on softmax(Q / {temperature:g}) (`distill.temperature`)" if temperature else ""
        branch_lines = [f"- attention branch: `{branch_path}`, validation agreement with this DQN "
                        f"{validation['agreement']:.3f} on {validation['states']} held-out states{labels}"]  # fmt: skip
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    env = state["config"]["env"]
    card = destination.with_suffix(".md")
    write_text_atomic(
        card,
        "\n".join([
            f"# {destination.stem}\n",
            f"DQN for input {describe_inputs(env)}.\n",
            f"- command: `{command}`",
            f"- exported at commit `{commit}`",
            *describe_training(state),
            *run_lines(run, state),
            *evaluation_lines(evaluation),
            *evaluation_lines(baselines, baseline=True),
            *branch_lines,
            f'- load: `abn_torchrl.agents.load_dqn("{destination}")`\n',
        ]),
    )  # fmt: skip
    return (*written, card)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=Path, help="a train_dqn run folder or its checkpoint")
    parser.add_argument("--name", required=True, help="file stem under checkpoints/, e.g. dqn_semantic")
    parser.add_argument("--evaluation", type=Path, nargs="+", required=True,
                        help="navigation.json files of python -m abn_torchrl.evaluate with RUN among its "
                             "checkpoints (e.g. one with the seen and unseen columns, one with the real one); "
                             "RUN's rows are kept")  # fmt: skip
    parser.add_argument("--baselines", type=Path, nargs="+", default=[],
                        help="navigation.json files whose rows of agents without the camera (the follower, the "
                             "blind DQN) on the same trials go on the card for comparison")  # fmt: skip
    parser.add_argument("--command", required=True, help="the training command, for the model card")
    parser.add_argument("--branch", type=Path, default=None, help="a distill run on RUN: its branch is exported too")
    parser.add_argument("--out-dir", type=Path, default=Path("checkpoints"))
    args = parser.parse_args(argv)
    rows = [row for path in args.evaluation for row in agent_rows(json.loads(path.read_text()), args.run)]
    if not rows:
        parser.error(f"--evaluation {' '.join(map(str, args.evaluation))} holds no row of {args.run} (python -m "
                     "abn_torchrl.evaluate checkpoint=RUN)")  # fmt: skip
    try:
        baselines = [row for path in args.baselines for row in baseline_rows(json.loads(path.read_text()), args.run)]
        written = export_agent(args.run, args.out_dir / f"{args.name}.pt", rows, args.command, args.branch, baselines)
    except CheckpointError as err:
        parser.error(str(err))
    for path in written:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
