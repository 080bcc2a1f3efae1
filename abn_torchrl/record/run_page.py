"""One page per pipeline run: ``README.md`` in the run folder shows every figure and table in stage order,
with one line on how to read each. Links are relative, so the page renders on GitHub as it is."""

from __future__ import annotations

import re
from pathlib import Path

from abn_torchrl.atomic import write_text_atomic

# Per stage: (glob under the run folder, how to read it). A table (.md) is inlined, a figure embedded.
STAGES: list[tuple[str, list[tuple[str, str]]]] = [
    ("1. Tour: the scripted follower on every layout", [
        ("maps/topdown_*.png", "Top-down map: walls, furniture (red), the clutter the planner does not know "
                               "(hatched purple), the RRT* path (blue) with its sub-goals, and the follower's "
                               "trajectory (black); it drives blind, so it collides where clutter stands on the path."),
        ("views/ego_*.png", "What each sensor sees along that episode, in the simulator's look and the held-out "
                            "real look."),
    ]),
    ("2. DQN training", [
        ("dqn/learning_curves.png", "Training return, success and loss per frame, and the greedy success of the "
                                    "periodic evaluations that pick best.pt."),
    ]),
    ("3. Navigation (the paper's Table I)", [
        ("navigation.md", ""),
        ("camera_reliance.png", "Share of states with clutter in view whose greedy action changes when the same pose "
                                "is rendered without it: how much the agent uses its camera."),
        ("trajectories/*.png", "Held-out episodes drawn on the top-down map, one per outcome (success, collision, "
                               "time-out); the file name says the agent, column, home and seed."),
    ]),
    ("4. Attention branch", [
        ("attention/distill_curves.png", "Branch training: loss, agreement of its action with the frozen DQN's on "
                                         "held-out episodes, and the learning rate."),
        ("attention/maps/per_action_average.png", "Paper Fig. 4: mean input and mean attention map per chosen action; "
                                                  "the titles give the left / middle / right mass shares."),
        ("attention/maps/subgoal_sweep.png", "Paper Fig. 5: the same images with the sub-goal ahead and at +-pi/4; "
                                             "the attention should follow the sub-goal."),
        ("attention/maps/rollout_*.gif", "An episode with its attention map at every step, beside the top-down map."),
    ]),
    ("5. Real proxy", [
        ("segnet/segnet_predictions.png", "SegNet on held-out views: real-look RGB, its predicted classes, the truth."),
        ("real_demo/real_demo_*.gif", "Paper Fig. 7: real-look RGB -> SegNet -> DQN with its attention map."),
    ]),
    ("6. Explanation quality", [
        ("explain/auc.md", ""),
        ("explain/deletion*.png", "Deletion curves (lower is better): the DQN's score as the most salient pixels go, "
                                  "per substrate (the title names it)."),
        ("explain/insertion.png", "Insertion curves (higher is better): the score as salient pixels come back into a "
                                  "blurred image."),
        ("explain/*/decisive_examples.png", "States whose decision a clutter item caused (outlined): every method's "
                                            "map should cover the outline."),
        ("explain/*/examples.png", "Every method's map of the DQN's chosen action on held-out states."),
        ("explain/*/per_action_average.png", "Fig. 4 on the study's held-out states."),
        ("explain/*/sanity.png", "Sanity check: maps of the trained model beside those of a randomised one; a "
                                 "faithful method changes."),
    ]),
]  # fmt: skip


def _inline_table(path: Path, level: int = 3) -> str:
    """A markdown file's text with its headings moved below ``level``, so it nests under the stage."""
    return re.sub(r"^(#+) ", lambda m: "#" * min(6, len(m.group(1)) + level - 1) + " ", path.read_text(), flags=re.M)


def write_run_page(run_dir: Path, title: str = "Pipeline run") -> Path:
    """Write ``run_dir/README.md`` from what the run folder holds; returns its path."""
    run_dir = Path(run_dir)
    lines = [f"# {title}: `{run_dir.name}`", "", "Every figure and table of this run, in the order the pipeline made "
             "them. The config is `config.yaml`; numbers are in the JSON files beside each table.", ""]  # fmt: skip
    for stage, entries in STAGES:
        found = [(path, how) for pattern, how in entries for path in sorted(run_dir.glob(pattern))]
        if not found:
            continue
        lines += [f"## {stage}", ""]
        for path, how in found:
            relative = path.relative_to(run_dir).as_posix()
            if path.suffix == ".md":
                lines += [f"From [`{relative}`]({relative}):", "", _inline_table(path), ""]
            else:
                lines += [f"**`{relative}`**: {how}", "", f"![{relative}]({relative})", ""]
    page = run_dir / "README.md"
    write_text_atomic(page, "\n".join(lines))
    return page
