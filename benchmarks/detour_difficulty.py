"""Which held-out episodes the clutter forces a long detour in, and how the agents fare on them (a
measurement, not a test).

    python benchmarks/detour_difficulty.py [NAME=]NAVIGATION_JSON... [--columns seen unseen] [--episodes 50]
                                           [--seed 2000000] [--out DIR]

For every episode of a Table I column, the detour ratio: the robot's shortest way from start to goal on the
true map (clutter included) over its shortest way on the map the path was planned on (both on the geodesic
grid of ``envs.geodesic``, for the robot's centre). A ratio near 1 means the clutter can be passed beside the
planned path; a large one that the way round leaves the path and its sub-goals for metres. And the planner's
own detour: the RRT* path's length over the shortest way at the planner's inflation (robot radius plus
planning margin), above 1 where RRT*'s budget ended on a longer way round than it had to take. And the room
on the roomiest way: the largest clearance that the robot's centre can keep all the way from start to goal
on the true map, less the robot's radius (the side room left at the way's narrowest point). The agents'
``navigation.json`` files (``python -m abn_torchrl.evaluate``) give each one's outcome per episode (``NAME=``
renames a file's learned agent in the tables); each file's trials must be these episodes (their RRT* path
lengths are checked). Writes ``detour_difficulty.md`` and ``.json`` to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf
from scipy import ndimage
from tqdm import tqdm

from abn_torchrl.envs import make_env
from abn_torchrl.envs.evaluation import base_env
from abn_torchrl.envs.geodesic import GeodesicDistance
from abn_torchrl.evaluate import evaluation_config

BINS = (0.0, 1.15, 1.5, 2.0, math.inf)  # ratio bins (a grid way can be a little longer than the RRT* path)
# side-room bins in metres: clutter is placed so that 0.15 m remains (``env.clutter.reach_margin_m``)
ROOM_BINS = (0.0, 0.2, 0.25, 0.3, 0.4, math.inf)


def shortest_way(values: np.ndarray, clearance, start, goal, robot_radius: float) -> float:
    """The robot centre's geodesic distance from ``start`` to ``goal`` on a clearance grid."""
    grid = GeodesicDistance.from_clearance(values, clearance.xs, clearance.ys, robot_radius)
    return grid.at(grid.field(goal, grid.resolution), start)


def roomiest_way_clearance(values: np.ndarray, clearance, start, goal) -> float:
    """The largest clearance ``c`` such that cells of clearance >= ``c`` (8-connected) join the start's cell to the
    goal's: the narrowest point of the roomiest way (bisected to a millimetre; the grid's cells, 2.5 cm, make it
    up to half a cell narrower than the continuous way)."""
    start, goal = (
        (int(np.abs(clearance.ys - y).argmin()), int(np.abs(clearance.xs - x).argmin())) for x, y in (start, goal)
    )
    low, high = 0.0, float(min(values[start], values[goal]))
    while high - low > 1e-3:
        middle = (low + high) / 2
        labels, _ = ndimage.label(values >= middle, structure=np.ones((3, 3)))
        low, high = (middle, high) if labels[start] and labels[start] == labels[goal] else (low, middle)
    return low


def episode_detours(env_cfg: dict, seeds: range) -> list[dict]:
    """Per episode seed: its home, RRT* path length, shortest ways on the planned-on map and the true map."""
    env = make_env(env_cfg)
    core = base_env(env).core
    rows = []
    for seed in tqdm(seeds, desc=f"episodes ({env_cfg['layout'][0]}, ...)", unit="episode"):
        env.set_seed(seed)
        env.reset()
        episode, radius = core.episode, core.config.robot_radius
        planned_on = episode.home.clearance_map  # in the sim columns the path is planned on the home without clutter
        clutter = episode.world.layout.clutter
        true_values = core.sampler.clutter.true_clearance(planned_on, clutter) if clutter else planned_on.values
        grid = np.stack(np.meshgrid(planned_on.xs, planned_on.ys, indexing="xy"), axis=-1).reshape(-1, 2)
        # exact beyond the reach that true_clearance recomputes (it only needs to tell where the robot fits)
        exact = np.minimum(planned_on.values, episode.world.clutter_clearance(grid).reshape(planned_on.values.shape))
        start, goal = episode.start[:2], episode.goal
        side_room = roomiest_way_clearance(exact, planned_on, start, goal) - radius
        on_map = shortest_way(planned_on.values, planned_on, start, goal, radius)
        on_true = shortest_way(true_values, planned_on, start, goal, radius)
        planner_shortest = shortest_way(planned_on.values, planned_on, start, goal, core.sampler.inflation)
        path_length = float(np.linalg.norm(np.diff(episode.path, axis=0), axis=1).sum())
        rows.append({"seed": seed, "layout": episode.world.layout.name, "clutter": len(clutter),
                     "path_length_m": path_length, "shortest_on_map_m": on_map, "shortest_on_true_map_m": on_true,
                     "detour_ratio": on_true / on_map, "planner_shortest_m": planner_shortest,
                     "path_excess": path_length / planner_shortest,
                     "roomiest_way_side_room_m": side_room})  # fmt: skip
    env.close()
    return rows


OUTCOMES = ("success", "clutter collision", "other collision", "stalled time-out", "time-out")


def outcome(trial: dict) -> str:
    """One of :data:`OUTCOMES` for a trial of ``navigation.json``."""
    if trial["success"]:
        return "success"
    if trial["collision"]:
        return "clutter collision" if trial.get("clutter_collision") else "other collision"
    return "stalled time-out" if trial.get("stalled") else "time-out"


def agent_outcomes(
    path: Path, column: str, episodes: list[dict], name: str | None = None
) -> list[tuple[str, list[str], bool]]:
    """Each agent's name, :func:`outcome` per episode in ``column`` of a ``navigation.json`` and whether it is a
    learned camera agent (evaluated from a checkpoint with a camera input; not a scripted or blind baseline);
    its trials must be ``episodes``."""
    outcomes = []
    for row in json.loads(path.read_text()):
        if row.get("column") != column:
            continue
        trials = {t["seed"]: t for t in row["trials_detail"]}
        for episode in episodes:
            trial = trials[episode["seed"]]
            if trial["layout"] != episode["layout"] or not math.isclose(
                trial["path_length_m"], episode["path_length_m"], rel_tol=1e-6
            ):
                raise SystemExit(f"{path}: episode {episode['seed']} is not this env's ({trial['layout']}, "
                                 f"{trial['path_length_m']:.3f} m against {episode['layout']}, "
                                 f"{episode['path_length_m']:.3f} m)")  # fmt: skip
        learned = bool(row["checkpoint"])
        outcomes.append((name if name and learned else row["agent"], [outcome(trials[e["seed"]]) for e in episodes],
                         learned and row["input"] != "blind"))  # fmt: skip
    return outcomes


def table(
    title: str, values: np.ndarray, agents: dict[str, list[str]], learned: list[str], edges: tuple[float, ...] = BINS
) -> list[str]:
    """Markdown: every agent's successes per bin of ``values`` (one per episode; bins between ``edges``), the
    learned camera agents' mean success rate and how their trials in each bin ended."""
    bins = [(low, high) for low, high in zip(edges[:-1], edges[1:], strict=True)]
    masks = [(values >= low) & (values < high) for low, high in bins]
    names = [f"{low:g}-{high:g}" if high < math.inf else f">= {low:g}" for low, high in bins]
    lines = [f"#### {title}", "", "| agent | " + " | ".join(f"{n} ({int(m.sum())} episodes)" for n, m in
                                                        zip(names, masks, strict=True)) + " | all |",
             "|---|" + "---:|" * (len(bins) + 1)]  # fmt: skip
    for agent, ends in agents.items():
        won = np.array(ends) == "success"
        cells = [f"{int(won[m].sum())}/{int(m.sum())}" if m.any() else "-" for m in masks]
        lines.append(f"| {agent} | " + " | ".join(cells) + f" | {int(won.sum())}/{len(won)} |")
    if not learned:
        return lines
    ends = np.array([agents[name] for name in learned])  # (agents, episodes)
    for end in OUTCOMES:
        share = ends == end
        cells = [f"{share[:, m].mean():.2f}" if m.any() else "-" for m in masks]
        lines.append(f"| share of {end}, the {len(learned)} learned camera agents | " + " | ".join(cells) +
                     f" | {share.mean():.2f} |")  # fmt: skip
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("navigation", nargs="*", help="[NAME=]navigation.json of evaluated agents")
    parser.add_argument("--columns", nargs="+", default=["seen", "unseen"], choices=["seen", "unseen"])
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=2_000_000)
    parser.add_argument("--out", type=Path, default=Path("outputs/detour_difficulty"))
    args = parser.parse_args()
    cfg = evaluation_config()
    seeds = range(args.seed, args.seed + args.episodes)
    report = {"machine": platform.node(), "seeds": [seeds.start, seeds.stop - 1], "columns": {}}
    lines = [f"Detour ratio: the shortest way from start to goal on the true map over that on the planned-on map "
             f"(the robot centre's geodesic grid); episodes {seeds.start}-{seeds.stop - 1}.", ""]  # fmt: skip
    for column in args.columns:
        env_cfg = OmegaConf.to_container(OmegaConf.merge(cfg.env, {"layout": list(cfg.homes[column])}), resolve=True)
        episodes = episode_detours(env_cfg, seeds)
        agents, learned = {}, []
        for given in args.navigation:
            rename, _, path = given.rpartition("=")
            path = Path(path)
            for name, ends, camera_agent in agent_outcomes(path, column, episodes, rename or None):
                name = name if name not in agents else f"{name} ({path.parent.name})"
                agents[name] = ends
                learned += [name] * camera_agent
        report["columns"][column] = {"episodes": episodes, "agents": agents}
        lines.append(f"### {column} homes")
        for key, title, edges in (
            ("detour_ratio", "by the clutter's detour: shortest way on the true map / on the planned-on map", BINS),
            ("path_excess", "by the planner's detour: RRT* path / shortest way at the planner's inflation", BINS),
            (
                "roomiest_way_side_room_m",
                "by the side room on the roomiest way (m): its narrowest clearance less the robot's radius",
                ROOM_BINS,
            ),
        ):
            values = np.array([e[key] for e in episodes])
            lines += ["", *table(title, values, agents, learned, edges), "",
                      f"Over the {len(values)} episodes: median {np.median(values):.2f}, 90th percentile "
                      f"{np.percentile(values, 90):.2f}, max {values.max():.2f}.", ""]  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "detour_difficulty.json").write_text(json.dumps(report, indent=1))
    (args.out / "detour_difficulty.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
