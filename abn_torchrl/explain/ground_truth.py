"""Ground-truth causes from counterfactual renders: where an explanation should point.

With unmapped clutter a cause is known exactly. At a state with a clutter item in view, render the
same pose without that one item: when the frozen DQN's greedy action changes, the item's pixels
(from the renderer's per-entity ids) caused the decision. On such *decisive* states every saliency
method is scored by

- the **pointing game**: does the map's maximum fall on the item, dilated by ``dilation`` pixels?
  (ties between maximal pixels count by their share on the item, the expected hit of a random pick);
- the **mass ratio**: the share of the map's mass on the item over the item's share of the pixels
  (1 = no better than spreading mass evenly; maps are shifted to a minimum of 0 first);
- the **ratio among obstacles**: the same ratio within the furniture pixels only (the item's share of
  the map's furniture mass over its share of the furniture pixels). A map that lights up every
  obstacle alike scores 1: this one asks for the obstacle that decided, not for obstacles. States
  whose only furniture in view is the item score 1 for every method;
- the **class mass**: the share of the map's mass on each semantic class (floor, wall, furniture),
  beside each class's share of the pixels: where a method looks when it misses the item.

:func:`collect_decisive_states` runs the DQN and gathers the states; :func:`score_methods` scores
the maps with episode-bootstrap intervals and paired tests against the attention map.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from scipy.ndimage import binary_dilation
from tqdm import tqdm

from abn_torchrl.envs import make_env
from abn_torchrl.envs.counterfactual import clutter_masks, counterfactual_observation
from abn_torchrl.envs.evaluation import base_env
from abn_torchrl.explain.statistics import bootstrap_mean, paired_comparison
from abn_torchrl.modules import NavQNetwork
from abn_torchrl.scene.renderer import FURNITURE, SEMANTIC_CLASSES

GROUND_TRUTH_SCORES = ("pointing", "mass_ratio", "obstacle_ratio")


@dataclass
class DecisiveStates:
    """States where hiding one clutter item changes the DQN's greedy action, one row per (state, item).

    ``without_item`` is the same pose rendered without the item (the counterfactual input, an
    in-distribution deletion substrate); ``masks`` are the item's pixels in view and ``classes`` the
    semantic class of every pixel (whatever the DQN's input type). ``candidates``
    counts the visited states with clutter in view (within the distance, enough pixels),
    ``decisive`` those with at least one decisive item, and ``visited`` all visited states (before
    the per-episode cap on rows)."""

    images: torch.Tensor
    without_item: torch.Tensor
    subgoals: torch.Tensor
    masks: torch.Tensor
    classes: torch.Tensor
    actions: torch.Tensor
    episodes: np.ndarray
    visited: int
    candidates: int
    decisive: int

    def __len__(self) -> int:
        return len(self.images)

    @property
    def class_pixels(self) -> dict[str, float]:
        """Each semantic class's share of the rows' pixels (what a map spread evenly puts on it)."""
        return {name: float((self.classes == c).float().mean()) for c, name in enumerate(SEMANTIC_CLASSES)}

    @property
    def other_obstacles_share(self) -> float:
        """Share of the rows with furniture in view besides the decisive item."""
        return float(((self.classes == FURNITURE) & ~self.masks).flatten(1).any(1).float().mean())

    @property
    def decisive_share(self) -> float:
        """Share of the states with clutter in view where some item is decisive (camera reliance, per item)."""
        return self.decisive / self.candidates if self.candidates else float("nan")


def collect_decisive_states(
    dqn: NavQNetwork,
    env_cfg: dict,
    states: int,
    seed: int,
    *,
    epsilon: float = 0.05,
    max_distance_m: float = 1.5,
    min_pixels: int = 8,
    max_per_episode: int = 20,
    max_episodes: int = 1000,
) -> DecisiveStates:
    """Run the DQN (epsilon-greedy, episodes ``seed``, ``seed + 1``, ...) until ``states`` decisive
    (state, item) rows are gathered, at most ``max_per_episode`` per episode (a greedy loop in front of
    a box would otherwise fill the set with one pose). An item is tested when at least ``min_pixels``
    of it are nearer than ``max_distance_m``; the explained action is the greedy one. An agent whose
    action never depends on the clutter gives no rows after ``max_episodes``."""
    env = make_env(env_cfg, seed=seed)
    rng = np.random.default_rng(seed)
    rows: dict[str, list] = {key: [] for key in ("images", "without_item", "subgoals", "masks", "classes", "actions",
                                                 "episodes")}  # fmt: skip
    counts = {"visited": 0, "candidates": 0, "decisive": 0}
    current = {"episode": seed, "rows": 0}  # the episode being run, and its rows so far

    def greedy(td) -> int:
        with torch.no_grad():
            return int(dqn(td["image"][None], td["subgoal_features"][None]).argmax(-1))

    def policy(td):
        action = greedy(td)
        core = base_env(env).core
        tested = [i for i, near in enumerate(clutter_masks(core, max_distance_m)) if near.sum() >= min_pixels]
        counts["visited"] += 1
        if tested:
            counts["candidates"] += 1
            ids, _ = core.renderer.entity_view(core.pose)
            flipped = []
            for i in tested:
                counterfactual = counterfactual_observation(env, td, [i])
                if greedy(counterfactual) != action:
                    flipped.append((i, counterfactual["image"]))
            counts["decisive"] += bool(flipped)
            for i, without_item in flipped[: max(0, max_per_episode - current["rows"])]:
                rows["images"].append(td["image"].clone())
                rows["without_item"].append(without_item)
                rows["subgoals"].append(td["subgoal_features"].clone())
                rows["masks"].append(torch.from_numpy(ids == core.renderer.clutter_entity_ids[i]))
                rows["classes"].append(torch.from_numpy(core.renderer.classes_of(ids)))
                rows["actions"].append(action)
                rows["episodes"].append(current["episode"])
                current["rows"] += 1
                progress.update(1)
        if rng.random() < epsilon:
            action = int(rng.integers(env.action_spec.space.n))
        td["action"] = torch.tensor(action)
        return td

    with tqdm(total=states, desc="ground truth: decisive states", unit="state") as progress:
        while len(rows["images"]) < states and current["episode"] < seed + max_episodes:
            env.set_seed(current["episode"])
            env.rollout(base_env(env).config.max_steps, policy, break_when_any_done=True)
            current["episode"] += 1
            current["rows"] = 0
    env.close()
    if not rows["images"]:  # an agent that never reacts to the clutter (the blind DQN): no rows
        return DecisiveStates(torch.empty(0), torch.empty(0), torch.empty(0), torch.empty(0, dtype=torch.bool),
                              torch.empty(0, dtype=torch.uint8), torch.empty(0, dtype=torch.long),
                              np.empty(0, dtype=np.int64), **counts)  # fmt: skip
    return DecisiveStates(
        images=torch.stack(rows["images"][:states]),
        without_item=torch.stack(rows["without_item"][:states]),
        subgoals=torch.stack(rows["subgoals"][:states]),
        masks=torch.stack(rows["masks"][:states]),
        classes=torch.stack(rows["classes"][:states]),
        actions=torch.tensor(rows["actions"][:states]),
        episodes=np.asarray(rows["episodes"][:states]),
        **counts,
    )


def pointing_hits(maps: torch.Tensor, masks: torch.Tensor, dilation: int = 2) -> np.ndarray:
    """Per map (N, H, W): the share of its maximal pixels that lie on the mask dilated by ``dilation`` px."""
    grown = masks.numpy()
    if dilation:
        grown = binary_dilation(grown, structure=np.ones((1, 3, 3), bool), iterations=dilation)
    maps = maps.numpy()
    peak = maps == maps.reshape(len(maps), -1).max(1)[:, None, None]
    return (peak & grown).sum((1, 2)) / peak.sum((1, 2))


def mass_shares(maps: torch.Tensor, region: np.ndarray, within: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Per map (shifted to a minimum of 0): the share of its mass within ``within`` (default: all pixels)
    that lies on ``region`` (N, H, W bools), and the share of those pixels that ``region`` covers. A map
    with no mass there counts as spread evenly (its share is the pixels')."""
    maps = maps.numpy().astype(np.float64)
    maps = maps - maps.reshape(len(maps), -1).min(1)[:, None, None]
    within = np.ones_like(region) if within is None else within
    pixels = (region & within).sum((1, 2)) / np.maximum(within.sum((1, 2)), 1)
    total = (maps * within).sum((1, 2))
    mass = np.where(total > 0, (maps * (region & within)).sum((1, 2)) / np.where(total > 0, total, 1), pixels)
    return mass, pixels


def mass_ratios(maps: torch.Tensor, masks: torch.Tensor) -> np.ndarray:
    """Per map: (map mass on the mask / total mass) / (mask pixels / all pixels), with each map shifted
    to a minimum of 0; a constant map scores 1."""
    mass, pixels = mass_shares(maps, masks.numpy())
    return mass / pixels


def obstacle_ratios(maps: torch.Tensor, masks: torch.Tensor, classes: torch.Tensor) -> np.ndarray:
    """Per map: (its mass on the mask / its mass on furniture) / (mask pixels / furniture pixels), each map
    shifted to a minimum of 0; 1 where the map has no mass on furniture or the mask is all the furniture."""
    mass, pixels = mass_shares(maps, masks.numpy(), within=classes.numpy() == FURNITURE)
    return mass / pixels


def class_mass(maps: torch.Tensor, classes: torch.Tensor) -> dict[str, float]:
    """Per semantic class: the mean over states of the map's share of mass on the class's pixels, with
    each map shifted to a minimum of 0 (a constant map gives the class's share of the pixels)."""
    return {name: float(mass_shares(maps, classes.numpy() == c)[0].mean()) for c, name in enumerate(SEMANTIC_CLASSES)}


def score_methods(maps: dict[str, torch.Tensor], states: DecisiveStates, reference: str, *, dilation: int = 2,
                  n_boot: int = 2000) -> dict:  # fmt: skip
    """Per method: the pointing-game hit rate, the mean mass ratio and the mean ratio among obstacles with
    episode-bootstrap 95 % intervals, the paired difference to ``reference`` (bootstrap interval, Wilcoxon
    over episodes), and the share of its mass per semantic class (:func:`class_mass`)."""
    per_state = {name: {"pointing": pointing_hits(m, states.masks, dilation),
                        "mass_ratio": mass_ratios(m, states.masks),
                        "obstacle_ratio": obstacle_ratios(m, states.masks, states.classes)}
                 for name, m in maps.items()}  # fmt: skip
    result = {}
    for name, scores in per_state.items():
        result[name] = {score: bootstrap_mean(values, n_boot=n_boot, seed=k, clusters=states.episodes)
                        for k, (score, values) in enumerate(scores.items())}  # fmt: skip
        if name != reference:
            result[name]["paired_with_" + reference] = {
                score: paired_comparison(per_state[reference][score], values, n_boot=n_boot, seed=k,
                                         clusters=states.episodes)
                for k, (score, values) in enumerate(scores.items())
            }  # fmt: skip
        result[name]["class_mass"] = class_mass(maps[name], states.classes)
    return result
