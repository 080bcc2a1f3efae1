"""The run page: every figure and table of a run folder, in stage order, with relative links."""

from __future__ import annotations

import re

from abn_torchrl.record import write_run_page


def test_the_page_lists_what_the_run_holds_in_stage_order(tmp_path):
    files = ["explain/auc.md", "explain/pipeline/decisive_examples.png", "maps/topdown_living_room_seed0.png",
             "navigation.md", "trajectories/dqn_seen_living_room_seed2000000_success.png",
             "dqn/checkpoints/best.pt"]  # fmt: skip
    for name in files:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("## Table I\n\n| a | b |\n|---|---|\n| 1 | 2 |\n" if name.endswith(".md") else "x")
    page = write_run_page(tmp_path)
    text = page.read_text()
    assert page == tmp_path / "README.md"
    links = re.findall(r"!\[[^]]*\]\(([^)]+)\)", text)
    assert links == ["maps/topdown_living_room_seed0.png", "trajectories/dqn_seen_living_room_seed2000000_success.png",
                     "explain/pipeline/decisive_examples.png"]  # fmt: skip
    assert all((tmp_path / link).exists() for link in links)
    assert text.index("## 1. Tour") < text.index("## 3. Navigation") < text.index("## 6. Explanation quality")
    assert "## 2. DQN training" not in text  # nothing of that stage in the folder
    assert text.count("#### Table I") == 2 and "| 1 | 2 |" in text  # tables inlined, their headings nested
    assert "best.pt" not in text
