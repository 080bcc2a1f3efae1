"""What a greedy DQN does in its stalled time-outs (a measurement, not a test): replays the trials that an
evaluation marked ``stalled`` with the same checkpoint and episode seeds, and prints each one's last actions.

    python benchmarks/stall_actions.py CHECKPOINT NAVIGATION_JSON [--agent NAME] [--per-column 4] [--last 60]

``NAVIGATION_JSON`` is the ``navigation.json`` that ``python -m abn_torchrl.evaluate checkpoint=CHECKPOINT`` wrote
(``--agent``: its rows of that agent, when it holds several).
The seen and unseen columns replay in the checkpoint's own env config with the evaluate app's task (``TASK_KEYS``:
the clutter, the sub-goal tracking and ``collision_margin`` 0, whatever the checkpoint trained with) and the
column's homes; the real column is skipped. F = forward, L = turn left,
R = turn right; the replayed trial must end as the evaluation's did, or the script says so.
"""

from __future__ import annotations

import argparse
import collections
import json
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from abn_torchrl.agents import load_dqn
from abn_torchrl.config import CONF_DIR
from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import rollout_episode, stalled, trajectory_poses
from abn_torchrl.evaluate import env_overrides
from abn_torchrl.modules import carry_recurrent_state

ACTION_LETTERS = "FLR"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkpoint")
    parser.add_argument("navigation_json")
    parser.add_argument("--agent", help="the rows of this agent (needed when the file holds several)")
    parser.add_argument("--per-column", type=int, default=4, help="stalled trials replayed per column")
    parser.add_argument("--last", type=int, default=60, help="actions printed per trial")
    args = parser.parse_args()

    policy, cfg = load_dqn(args.checkpoint)
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        task = env_overrides(compose(config_name="evaluate", overrides=["checkpoint=[]"]))
    rows = json.loads(Path(args.navigation_json).read_text())
    agents = sorted({row["agent"] for row in rows})
    if (args.agent is None and len(agents) > 1) or args.agent not in (None, *agents):
        parser.error(f"--agent: choose one of {agents}")
    for column in rows:
        if column["column"] == "real" or args.agent not in (None, column["agent"]):
            continue
        env_cfg = OmegaConf.merge(cfg.env, task, {"layout": column["layouts"]})
        env = make_env(OmegaConf.to_container(env_cfg, resolve=True))
        env = carry_recurrent_state(env, policy)
        stalls = [t for t in column["trials_detail"] if t.get("stalled")][: args.per_column]
        print(f"{column['column']}: {column['stalled_timeouts']} of {column['timeouts']} time-outs stalled")
        for trial in stalls:
            with torch.no_grad():
                rollout = rollout_episode(env, policy, trial["seed"])
            actions = rollout["action"].argmax(-1) if rollout["action"].ndim > 1 else rollout["action"]
            tail = "".join(ACTION_LETTERS[a] for a in actions[-args.last :].tolist())
            counts = collections.Counter(ACTION_LETTERS[a] for a in actions[-100:].tolist())
            same = len(rollout) == trial["steps"] and stalled(trajectory_poses(rollout))
            print(f"  {trial['layout']} seed {trial['seed']}: {tail}  last 100 {dict(counts)}"
                  f"{'' if same else '  (replay differs from the evaluation)'}")  # fmt: skip


if __name__ == "__main__":
    main()
