"""The export command line: an agent, its attention branch and a model card from its rows of several
``navigation.json`` files."""

from __future__ import annotations

import json
import shutil

import pytest

from abn_torchrl.agents import load_branch, load_dqn_network
from abn_torchrl.checkpoint import load_checkpoint, save_checkpoint
from abn_torchrl.export import describe_inputs, describe_training, evaluation_lines, main


def row(checkpoint: str | None, column: str, successes: int, agent: str = "dqn", input: str = "semantic") -> dict:
    return {"checkpoint": checkpoint, "agent": agent, "input": input, "column": column, "layouts": ["living_room"],
            "trials": 10, "successes": successes, "collisions": 2, "mean_final_distance_m": 0.5,
            "spl": 0.4}  # fmt: skip


def export(run, tmp_path, *evaluation, branch=None, baselines=()) -> list[str]:
    extra = (["--branch", str(branch)] if branch else []) + (["--baselines", *map(str, baselines)] if baselines else [])
    return [str(run), "--name", "dqn_semantic", "--evaluation", *map(str, evaluation), "--command", "train ...",
            "--out-dir", str(tmp_path / "out"), *extra]  # fmt: skip


def test_the_card_keeps_the_agent_rows_of_every_file_and_the_branch_follows_the_agent(tiny_distill_run, tmp_path):
    distill_run, _ = tiny_distill_run
    agent = load_checkpoint(distill_run, "attention_branch")["dqn_checkpoint"]
    sim, real = tmp_path / "sim.json", tmp_path / "real.json"
    sim.write_text(json.dumps([row(agent, "seen", 7), row("other.pt", "seen", 9), row(None, "seen", 0),
                               row(agent, "unseen", 5)]))  # fmt: skip
    real.write_text(json.dumps(row(agent, "real", 3)))  # evaluate writes a lone result as one object
    main(export(agent, tmp_path, sim, real, branch=distill_run))
    card = (tmp_path / "out" / "dqn_semantic.md").read_text()
    assert [line.split(",")[0] for line in card.splitlines() if "held-out trials" in line] == [
        "- seen homes (living_room)",
        "- unseen homes (living_room)",
        "- real homes (living_room)",
    ]
    assert "7/10 successes" in card and "3/10 successes" in card and "9/10" not in card and "0/10" not in card
    agreement = json.loads((distill_run / "distill.json").read_text())["validation"]["agreement"]
    assert f"validation agreement with this DQN {agreement:.3f}" in card
    branch_file = tmp_path / "out" / "attention_semantic.pt"
    exported_dqn = tmp_path / "out" / "dqn_semantic.pt"
    assert load_checkpoint(branch_file, "attention_branch")["dqn_checkpoint"] == str(exported_dqn)
    load_branch(branch_file, load_dqn_network(exported_dqn)[0])


def test_the_card_names_a_branch_trained_on_soft_labels(tiny_distill_run, tmp_path):
    distill_run, _ = tiny_distill_run
    state = load_checkpoint(distill_run, "attention_branch")
    cards = []
    for temperature in (0.0, 1.0):
        folder = tmp_path / f"t{temperature:g}"
        shutil.copytree(distill_run, folder / "distill")
        state["config"]["distill"]["temperature"] = temperature
        save_checkpoint(folder / "distill" / "checkpoints" / "attention_branch.pt", state)
        (folder / "sim.json").write_text(json.dumps([row(state["dqn_checkpoint"], "seen", 7)]))
        main(export(state["dqn_checkpoint"], folder, folder / "sim.json", branch=folder / "distill"))
        cards.append((folder / "out" / "dqn_semantic.md").read_text())
    assert "softmax(Q" not in cards[0]
    assert "held-out states, trained on softmax(Q / 1) (`distill.temperature`)" in cards[1]


def test_rows_of_agents_without_the_camera_follow_the_agents_own(tiny_distill_run, tmp_path):
    distill_run, _ = tiny_distill_run
    agent = load_checkpoint(distill_run, "attention_branch")["dqn_checkpoint"]
    mine, baselines = tmp_path / "mine.json", tmp_path / "baselines.json"
    mine.write_text(json.dumps(row(agent, "seen", 7)))
    without_camera = [row(None, "seen", 0, "follower", "blind"), row("b.pt", "seen", 1, "blind", "blind")]
    baselines.write_text(json.dumps([*without_camera, row(agent, "seen", 6), row("other.pt", "seen", 8)]))
    main(export(agent, tmp_path, mine, baselines=[baselines]))
    lines = [line for line in (tmp_path / "out" / "dqn_semantic.md").read_text().splitlines() if "held-out" in line]
    assert [line.split(" held-out")[0] for line in lines] == [
        "- seen homes (living_room), 10",
        "- baseline `follower`, seen homes (living_room), 10",
        "- baseline `blind`, seen homes (living_room), 10",
    ]
    assert "7/10" in lines[0] and "0/10" in lines[1] and "1/10" in lines[2]
    assert "6/10" not in " ".join(lines) and "8/10" not in " ".join(lines)  # the agent itself, another camera agent


def test_no_row_of_the_agent_or_a_branch_of_another_dqn_is_refused(tiny_distill_run, tmp_path, capsys):
    distill_run, _ = tiny_distill_run
    agent = load_checkpoint(distill_run, "attention_branch")["dqn_checkpoint"]
    others = tmp_path / "others.json"
    others.write_text(json.dumps([row("a.pt", "seen", 1), row(None, "seen", 2)]))
    with pytest.raises(SystemExit):
        main(export(agent, tmp_path, others))
    assert "holds no row of" in capsys.readouterr().err

    copy = tmp_path / "copy.pt"  # the same networks under another name: not the DQN the branch was distilled on
    save_checkpoint(copy, load_checkpoint(agent, "dqn"))
    mine = tmp_path / "mine.json"
    mine.write_text(json.dumps(row(str(copy), "seen", 1)))
    with pytest.raises(SystemExit):
        main(export(copy, tmp_path, mine, branch=distill_run))
    assert "was distilled on" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()  # checked before the first file is written


def test_the_card_gives_the_whole_runs_frames_and_time_when_its_selection_chose_earlier_weights(tiny_dqn_run, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(tiny_dqn_run, run)
    state = load_checkpoint(run, "dqn")
    summary = json.loads((run / "train.json").read_text())
    (run / "sim.json").write_text(json.dumps([row(str(run / "checkpoints" / "dqn.pt"), "seen", 7)]))

    def card() -> str:
        main(export(run, tmp_path, run / "sim.json"))
        return (tmp_path / "out" / "dqn_semantic.md").read_text()

    assert summary["frames"] == state["frames"] and "whole run" not in card()
    (run / "train.json").write_text(json.dumps(summary | {"frames": 638528, "wall_time_s": 3971.0}))
    assert (
        f"- the whole run: 638528 frames in 66.2 min (`train.json`); these weights are its checkpoint at "
        f"{state['frames']} frames" in card()
    )


def test_the_card_names_every_memory_the_network_reads():
    env = {"input": "semantic", "image_size": 64, "camera_fov_deg": 120, "layout": ["living_room"],
           "previous_action": 4, "obstacle_memory": 24, "obstacle_memory_range": 2.0}  # fmt: skip
    assert describe_inputs(env) == ("`semantic` (64 px, 120 deg camera, last 4 actions, a 24-bin obstacle memory of "
                                    "2 m), trained on layouts living_room")  # fmt: skip
    blind = env | {"input": "blind", "obstacle_memory_map": True}
    assert describe_inputs(blind) == ("`blind` (a constant 64 px image, last 4 actions, a 24-bin obstacle memory of "
                                      "2 m of the planner's map alone), trained on layouts living_room")  # fmt: skip
    assert describe_inputs(env | {"subgoal_lookahead": 2, "previous_action": 0}).startswith(
        "`semantic` (64 px, 120 deg camera, the 2 sub-goals after the current one, a 24-bin obstacle memory"
    )


def test_the_card_names_a_training_rule_that_ends_stalled_episodes():
    state = {"frames": 100, "updates": 3, "wall_time_s": 90.0, "config": {"train": {"num_workers": 2}}}
    assert describe_training(state) == ["- frames: 100 (3 optimiser steps, 2 collector workers)",
                                        "- wall time: 1.5 min on the 2-CPU machine"]  # fmt: skip
    state["config"]["train"] |= {"stall_limit": 32, "stall_penalty": -15.0}
    assert describe_training(state)[1] == ("- training episodes ended after 32 steps within 0.5 m, reward -15 "
                                           "(`train.stall_limit`)")  # fmt: skip


def test_the_card_names_the_training_env_s_collision_margin_failure_replay_and_proximity_reward():
    env = {"collision_margin": 0.08, "replay_failed": 0.5, "rewards": {"proximity": -0.25, "proximity_m": 0.15}}
    state = {"frames": 100, "updates": 3, "wall_time_s": 90.0, "config": {"train": {"num_workers": 2}, "env": env}}
    assert describe_training(state)[1:4] == [
        "- training crashes 8 cm before contact (`env.collision_margin`; evaluated at the true radius)",
        "- a training reset replayed a failed episode with probability 0.5 (`env.replay_failed`)",
        "- proximity reward -0.25 x (1 - gap / 0.15 m) (`env.rewards.proximity`)",
    ]


def test_the_card_names_the_dueling_head_and_drqs_shifts():
    train = {"num_workers": 2, "image_shift": 3}
    state = {"frames": 100, "updates": 3, "wall_time_s": 90.0, "config": {"train": train, "model": {"dueling": True}}}
    assert describe_training(state)[1:3] == [
        "- dueling head: Q = V + A - mean(A) from value and advantage streams (`model.dueling`)",
        "- DrQ: replayed images shifted by up to 3 px (`train.image_shift`)",
    ]


def test_the_card_names_a_fine_tuned_agents_start_and_its_walkers():
    train = {"num_workers": 2, "init_from": "checkpoints/dqn_semantic.pt"}
    env = {"clutter": {"walkers": 1}}
    state = {"frames": 100, "updates": 3, "wall_time_s": 90.0, "config": {"train": train, "env": env}}
    assert describe_training(state)[1:3] == [
        "- fine-tuned: started from the network of `checkpoints/dqn_semantic.pt` (`train.init_from`); the frames above "
        "are this run's alone",
        "- walkers crossing the planned path in every training episode: 1 (`env.clutter.walkers`)",
    ]


def test_a_card_line_says_when_its_trials_had_walkers():
    row = {"column": "seen", "layouts": ["living_room"], "trials": 2, "successes": 1, "mean_final_distance_m": 1.0,
           "collisions": 1, "spl": 0.25}  # fmt: skip
    assert evaluation_lines([row])[0].startswith("- seen homes (living_room), 2 held-out trials")
    assert evaluation_lines([row | {"walkers": 1}])[0].startswith(
        "- seen homes (living_room), 1 walker crossing the path, 2 held-out trials"
    )
