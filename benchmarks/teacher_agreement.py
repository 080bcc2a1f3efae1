"""How often a greedy DQN takes the geodesic teacher's action on the states it drives into itself (a measurement,
not a test): the on-policy agreement, beside the replay agreement that ``teacher_agreement`` logs in training.

    python benchmarks/teacher_agreement.py CHECKPOINT [--episodes 8] [--first-seed 1000000] [--show 60]
                                           [--forward-tolerance 0.0]

Runs greedy episodes in the checkpoint's own env config with the teacher's labels (``train.teacher_labels``' env),
from episode seed ``--first-seed`` on, and prints per episode the outcome, the agreement and the first ``--show``
actions above the teacher's (F = forward, L = turn left, R = turn right); then the agreement over all states, per
teacher action, and on the states where the agent turned back (a turn right after a left, or left after right).
"""

from __future__ import annotations

import argparse

import torch
from omegaconf import OmegaConf

from abn_torchrl.agents import load_dqn
from abn_torchrl.envs.evaluation import rollout_episode
from abn_torchrl.modules import recurrent_state_transforms
from abn_torchrl.train_dqn import TEACHER_KEY, make_training_env

ACTION_LETTERS = "FLR"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkpoint")
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--first-seed", type=int, default=1_000_000, help="the periodic evaluation's first seed")
    parser.add_argument("--show", type=int, default=60, help="actions printed per episode")
    parser.add_argument("--forward-tolerance", type=float, default=0.0,
                        help="the teacher drives on while its heading lands within this (m) of the best")  # fmt: skip
    args = parser.parse_args()

    policy, cfg = load_dqn(args.checkpoint)
    env = make_training_env(OmegaConf.to_container(cfg.env, resolve=True), teacher_labels=True, seed=0,
                            forward_tolerance_m=args.forward_tolerance,
                            recurrent_state=tuple(recurrent_state_transforms(policy)))  # fmt: skip
    actions, labels = [], []
    for seed in range(args.first_seed, args.first_seed + args.episodes):
        with torch.no_grad():
            rollout = rollout_episode(env, policy, seed)
        taken = rollout["action"].argmax(-1) if rollout["action"].ndim > 1 else rollout["action"]
        label = rollout[TEACHER_KEY]
        actions.append(taken), labels.append(label)
        last = rollout[-1]["next"]
        outcome = "success" if last["success"].item() else "collision" if last["collision"].item() else "time-out"
        print(f"seed {seed}: {outcome} after {len(taken)} steps, agreement {(taken == label).float().mean():.2f}")
        print("  agent   " + "".join(ACTION_LETTERS[a] for a in taken[: args.show].tolist()))
        print("  teacher " + "".join(ACTION_LETTERS[a] for a in label[: args.show].tolist()))
    taken, label = torch.cat(actions), torch.cat(labels)
    print(f"agreement over {len(taken)} states: {(taken == label).float().mean():.3f}")
    for action, letter in enumerate(ACTION_LETTERS):
        where = label == action
        if where.any():
            agrees = (taken[where] == action).float().mean()
            print(f"  teacher {letter}: {int(where.sum())} states, agent agrees on {agrees:.3f}")
    per_episode = [(a[1:], a[:-1], lab[1:]) for a, lab in zip(actions, labels, strict=True)]
    back = torch.cat([now + before == 3 for now, before, _ in per_episode])  # a left after a right or the reverse
    back_labels = torch.cat([lab for _, _, lab in per_episode])
    back_taken = torch.cat([now for now, _, _ in per_episode])
    if back.any():
        counts = torch.bincount(back_labels[back], minlength=3).tolist()
        agrees = (back_taken[back] == back_labels[back]).float().mean()
        print(f"  turned back on {int(back.sum())} states: agreement {agrees:.3f}, "
              f"the teacher said F / L / R on {counts[0]} / {counts[1]} / {counts[2]}")  # fmt: skip


if __name__ == "__main__":
    main()
