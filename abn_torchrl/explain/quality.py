"""Explanation quality: how faithful each saliency method is to the frozen DQN, with statistics and tables.

For every (DQN, attention branch) pair in ``runs``: visit held-out states with the DQN (spread over
episodes) -> compute each method's map of the DQN's greedy action -> deletion (to zeros, a blur and,
for semantic input, the floor class) and insertion curves scored by the frozen DQN (accuracy and
RISE's probability) and by the branch's own output -> AUCs with bootstrap intervals that resample
whole episodes within each run, paired tests against the attention map, pooled over the runs, per
run, and their spread across runs -> the ground truth of decisive clutter items
(:mod:`~abn_torchrl.explain.ground_truth`) -> the paper's Fig. 4 and 5 as numbers
(:mod:`~abn_torchrl.explain.paper_figures`) -> the model-randomisation sanity check ->
``explain.json``, ``auc.md``, curve plots and map grids (:func:`explain`, the stage that
``python -m abn_torchrl.explain`` and the pipeline run).
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from abn_torchrl.agents import deployed_env, load_branch, load_one_frame_dqn
from abn_torchrl.atomic import write_text_atomic
from abn_torchrl.config import StageJob
from abn_torchrl.distillation import collect_dataset, split_by_episode, sweep_picks, train_branch
from abn_torchrl.envs.core import ACTION_NAMES
from abn_torchrl.explain.figures import save_per_action_average
from abn_torchrl.explain.ground_truth import DecisiveStates, collect_decisive_states, score_methods
from abn_torchrl.explain.metrics import INSERTION_BLUR_SIGMA, auc, causal_curve
from abn_torchrl.explain.paper_figures import SIDES, nearest_obstacle_masks, side_of, subgoal_sweep, thirds_by_action
from abn_torchrl.explain.quality_figures import save_causal_curves, save_saliency_grid, save_sanity_maps
from abn_torchrl.explain.saliency import gaussian_blur, make_saliency
from abn_torchrl.explain.sanity import (
    feature_mean_maps,
    redrawn_branch_correlations,
    reinitialised,
    spearman_per_map,
    with_random_trunk,
)
from abn_torchrl.explain.statistics import bootstrap_mean, paired_comparison
from abn_torchrl.modules import AttentionBranch, ExplainedQNetwork, NavQNetwork
from abn_torchrl.transforms.segmentation import class_image

SCORES = ["dqn_accuracy", "dqn_probability", "branch_accuracy", "branch_probability"]
REFERENCE = "attention"
TARGET_BASELINES = ("visual_backprop", "random")
NEAREST_OBSTACLE = "nearest_obstacle"  # the ground truth's image prior (semantic and depth input)
GROUND_TRUTH_BASELINES = ("random", "edges", NEAREST_OBSTACLE, "visual_backprop", "grad_cam")
GROUND_TRUTH_SCORES = ("pointing", "deletion_to_counterfactual")  # summarised across runs
GROUND_TRUTH_SEED_OFFSET = 200_000  # the decisive states' episodes: after the study's states, before the sanity check's
CHUNK = 64
# causal curves: name -> (direction, substrate). "deletion" (to zeros) and "insertion" (from a blur) are
# RISE's; deletion to a blur, and for semantic input to the floor class (which deletes obstacles), stay
# in the input distribution, which zeros (no class at all) leave.
CURVES = {"deletion": ("deletion", "zeros"), "insertion": ("insertion", "blur"),
          "deletion_blur": ("deletion", "blur"), "deletion_floor": ("deletion", "floor")}  # fmt: skip


@dataclass
class ExplainJob(StageJob):
    """What the study reads: the (dqn, branch) checkpoint pairs by name, the ``explain`` group, the ``distill``
    group (the sanity check retrains a branch with it), the ``maps`` group (the sub-goal sweep's distance)
    and the seed of its held-out episodes (the app's config, or the pipeline's sub-trees)."""

    runs: Mapping[str, Mapping[str, str]]
    explain: DictConfig
    distill: DictConfig
    maps: DictConfig
    seed: int
    torch_threads: int = 1


def curve_substrates(images: torch.Tensor, env_cfg: dict | None) -> dict[str, tuple[str, torch.Tensor]]:
    """The causal curves for these images (``deletion_floor`` only for semantic input; of a frame stack, floor
    in every frame): name -> (direction, substrate images)."""
    semantic = env_cfg is not None and env_cfg.get("input") == "semantic"
    shape = (len(images), *images.shape[-2:])
    floor = class_image("floor", shape, env_cfg.get("semantic_encoding", "onehot")) if semantic else None
    if floor is not None:
        floor = floor.repeat(1, images.shape[-3] // floor.shape[-3], 1, 1)
    substrates = {
        "zeros": torch.zeros_like(images),
        "blur": gaussian_blur(images, INSERTION_BLUR_SIGMA),
        "floor": floor,
    }
    return {name: (direction, substrates[source]) for name, (direction, source) in CURVES.items()
            if source != "floor" or semantic}  # fmt: skip


def in_distribution_deletion(input_type: str) -> str:
    """The deletion curve whose substrate stays in the input distribution."""
    return "deletion_floor" if input_type == "semantic" else "deletion_blur"


def curve_names(per_run: dict[str, dict]) -> list[str]:
    """The causal curves the study computed (the same for every run and method)."""
    return [name for name in CURVES if name in next(iter(per_run.values()))[REFERENCE]]


def spread_states(dqn: NavQNetwork, env_cfg: dict, e: DictConfig, seed: int):
    """``e.states`` held-out states (fewer if the frames run out), at most ``e.max_states_per_episode`` of
    each episode (evenly spaced in it), from ``e.collected_frames`` consecutive frames of the DQN's own
    episodes; a greedy loop would otherwise fill the set with a few long episodes."""
    frames = collect_dataset(dqn, env_cfg, e.collected_frames, e.epsilon, seed)
    episode_ids = frames["collector", "traj_ids"]
    keep = []
    for episode in episode_ids.unique(sorted=True):
        members = torch.nonzero(episode_ids == episode)[:, 0]
        take = torch.linspace(0, len(members) - 1, min(len(members), e.max_states_per_episode)).round().long()
        keep.append(members[take.unique()])
    keep = torch.cat(keep)[: e.states]
    if len(keep) < e.states:  # the report gives the states and episodes each run has
        print(f"explain: {e.collected_frames} frames gave {len(keep)} states at {e.max_states_per_episode} per "
              f"episode, fewer than explain.states ({e.states}); raise explain.collected_frames for more")  # fmt: skip
    return frames[keep]


def forward_chunks(model: ExplainedQNetwork, images: torch.Tensor, subgoals: torch.Tensor):
    """The DQN's Q-values and the branch's logits, in chunks."""
    with torch.no_grad():
        outputs = [model(i, s) for i, s in zip(images.split(256), subgoals.split(256), strict=True)]
    return torch.cat([o[0] for o in outputs]), torch.cat([o[3] for o in outputs])


def score_function(model: ExplainedQNetwork, images: torch.Tensor, subgoals: torch.Tensor, temperature: float):
    """Images (N, C, H, W) -> the four :data:`SCORES` (N, 4), each against the decision that the DQN
    or the branch took on the unperturbed ``images``; the sub-goals stay fixed."""
    q, logits = forward_chunks(model, images, subgoals)
    dqn_action, branch_action = q.argmax(-1), logits.argmax(-1)

    def score(perturbed: torch.Tensor) -> torch.Tensor:
        q, logits = forward_chunks(model, perturbed, subgoals)
        return torch.stack([
            (q.argmax(-1) == dqn_action).float(),
            (q / temperature).softmax(-1).gather(-1, dqn_action[:, None])[:, 0],
            (logits.argmax(-1) == branch_action).float(),
            logits.softmax(-1).gather(-1, branch_action[:, None])[:, 0],
        ], dim=-1)  # fmt: skip

    return score


def saliency_maps(method, images: torch.Tensor, subgoals: torch.Tensor) -> tuple[torch.Tensor, float]:
    """Maps of every state, in chunks, and the seconds spent per map."""
    start = time.perf_counter()
    maps = torch.cat([method(i, s).detach() for i, s in zip(images.split(CHUNK), subgoals.split(CHUNK), strict=True)])
    return maps.float(), (time.perf_counter() - start) / len(images)


def method_options(e: DictConfig, seed: int) -> dict:
    return {"seed": seed, "smoothgrad_samples": e.smoothgrad_samples, "smoothgrad_noise": e.smoothgrad_noise,
            "ig_steps": e.ig_steps, "perturbation_sigma": e.perturbation_sigma,
            "perturbation_stride": e.perturbation_stride,
            "perturbation_blur_sigma": e.perturbation_blur_sigma}  # fmt: skip


def faithfulness_of_run(dqn: NavQNetwork, branch: AttentionBranch, images: torch.Tensor, subgoals: torch.Tensor,
                        cfg: ExplainJob, env_cfg: dict | None = None) -> dict:  # fmt: skip
    """Per method: all maps, seconds per map, and per causal curve (:func:`curve_substrates` of the
    run's ``env_cfg``) the per-state AUCs (N, 4) and mean curve."""
    e = cfg.explain
    curves_to_run = curve_substrates(images, env_cfg)
    score = score_function(ExplainedQNetwork(dqn, branch, "mean").eval(), images, subgoals, e.temperature)
    results = {}
    for name in tqdm(e.methods, desc="explain: deletion / insertion", unit="method"):
        method = make_saliency(name, dqn, branch, **method_options(e, cfg.seed))
        maps, seconds = saliency_maps(method, images, subgoals)
        results[name] = {"maps": maps, "seconds_per_map": seconds}
        for mode, (direction, substrate) in curves_to_run.items():
            curves = causal_curve(score, images, maps, direction, e.step, substrate, seed=cfg.seed)
            results[name][mode] = {"auc": auc(curves).numpy(), "mean_curve": curves.mean(0).numpy()}
    return results


def ground_truth_of_run(dqn: NavQNetwork, branch: AttentionBranch, env_cfg: dict, cfg: ExplainJob
                        ) -> tuple[DecisiveStates, dict[str, torch.Tensor], dict]:  # fmt: skip
    """The decisive-obstacle states of one DQN, every method's maps on them, and their scores: the
    pointing game and mass ratio (:func:`~abn_torchrl.explain.ground_truth.score_methods`), and the
    deletion AUC by DQN probability with the counterfactual render as substrate (pixels are moved to
    the same pose without the item: a deletion that stays in the input distribution). For semantic
    and depth input a model-free prior joins the methods: the nearest obstacle's pixels
    (:func:`~abn_torchrl.explain.paper_figures.nearest_obstacle_masks`)."""
    e, g = cfg.explain, cfg.explain.ground_truth
    truth = collect_decisive_states(dqn, env_cfg, g.states, cfg.seed + GROUND_TRUTH_SEED_OFFSET, epsilon=e.epsilon,
                                    max_distance_m=g.max_distance_m, min_pixels=g.min_pixels,
                                    max_per_episode=g.max_per_episode, max_episodes=g.max_episodes)  # fmt: skip
    counts = {"rows": len(truth), "episodes": len(np.unique(truth.episodes)), "visited": truth.visited,
              "with_clutter_in_view": truth.candidates, "decisive": truth.decisive,
              "decisive_share": truth.decisive_share}  # fmt: skip
    if len(truth) < 2:  # nothing to score: the agent's action does not depend on the clutter it sees
        return truth, {}, {"counts": counts, "methods": {}, "target": {}}
    maps = {}
    for name in tqdm(e.methods, desc="ground truth: maps", unit="method"):
        method = make_saliency(name, dqn, branch, **method_options(e, cfg.seed))
        maps[name] = saliency_maps(method, truth.images, truth.subgoals)[0]
    nearest = nearest_obstacle_masks(truth.images.numpy(), env_cfg)
    if nearest is not None:  # a prior that never looks at the DQN: the decisive item is often the nearest obstacle
        maps[NEAREST_OBSTACLE] = torch.from_numpy(nearest).float()
    scores = score_methods(maps, truth, REFERENCE, dilation=g.dilation, n_boot=e.bootstrap)
    counts |= {"class_pixels": truth.class_pixels, "other_obstacles_in_view": truth.other_obstacles_share}
    score = score_function(ExplainedQNetwork(dqn, branch, "mean").eval(), truth.images, truth.subgoals, e.temperature)
    for k, (name, method_maps) in enumerate(maps.items()):
        curves = causal_curve(score, truth.images, method_maps, "deletion", e.step, substrate=truth.without_item,
                              seed=cfg.seed)  # fmt: skip
        aucs = auc(curves)[:, SCORES.index("dqn_probability")].numpy()
        scores[name]["deletion_to_counterfactual"] = bootstrap_mean(aucs, n_boot=e.bootstrap, seed=k,
                                                                    clusters=truth.episodes)  # fmt: skip
        scores[name]["deletion_auc_per_state"] = aucs
    reference = scores[REFERENCE].pop("deletion_auc_per_state")
    for name in maps:
        if name != REFERENCE:
            scores[name]["paired_with_" + REFERENCE]["deletion_to_counterfactual"] = paired_comparison(
                reference, scores[name].pop("deletion_auc_per_state"), n_boot=e.bootstrap, clusters=truth.episodes
            )
    return truth, maps, {"counts": counts, "methods": scores, "target": ground_truth_target(scores)}


def ground_truth_target(scores: dict) -> dict:
    """Per baseline: is attention's pointing-game hit rate above it with the 95 % intervals apart, and its
    deletion AUC to the counterfactual (by DQN probability) below it with the intervals apart?"""
    ours = scores[REFERENCE]
    return {baseline: {"pointing_higher": ours["pointing"]["low"] > scores[baseline]["pointing"]["high"],
                       "deletion_lower": ours["deletion_to_counterfactual"]["high"]
                       < scores[baseline]["deletion_to_counterfactual"]["low"]}
            for baseline in GROUND_TRUTH_BASELINES if baseline in scores}  # fmt: skip


def paper_figures_of_run(dqn: NavQNetwork, branch: AttentionBranch, images: torch.Tensor, subgoals: torch.Tensor,
                         attention: torch.Tensor, truth: DecisiveStates, truth_attention: torch.Tensor | None,
                         env_cfg: dict, cfg: ExplainJob, run_dir: Path) -> dict:  # fmt: skip
    """Fig. 4 (per-action thirds, by nearest-obstacle side, and by decisive-item side), its figure, and
    Fig. 5 (sub-goal sweep) as numbers, for one run's attention maps."""
    actions = dqn(images, subgoals).argmax(-1).numpy()
    nearest = nearest_obstacle_masks(images.numpy(), env_cfg)
    sides = side_of(nearest) if nearest is not None else None
    save_per_action_average(run_dir / "per_action_average.png", images.numpy(), attention.numpy(), actions,
                            env_cfg["input"])  # fmt: skip
    explained = ExplainedQNetwork(dqn, branch, "mean").eval()
    out = {"fig4": thirds_by_action(attention.numpy(), actions, sides),
           "fig5": subgoal_sweep(explained, images, subgoals, cfg.maps.sweep_distance_m,
                                 env_cfg.get("subgoal_max_distance", 2.0))}  # fmt: skip
    if truth_attention is not None:
        out["fig4_decisive_item"] = thirds_by_action(truth_attention.numpy(), truth.actions.numpy(),
                                                     side_of(truth.masks.numpy()))  # fmt: skip
    return out


def paper_figures_table(figures: dict) -> str:
    def shares(x: dict) -> str:
        return " / ".join(f"{x[side]:.2f}" for side in SIDES) + f" (n={x['count']})" if x["count"] else "-"

    lines = ["## The paper's figures as numbers (attention map)", "",
             "Fig. 4: the attention mass share in the left / middle / right image thirds per chosen action, over "
             "all states, then split by the third the nearest obstacle is in (semantic: the lowest wall or furniture "
             "row; depth: the nearest pixels) and, on the ground-truth states, the third the decisive item is in. "
             "Fig. 5: the same images with the sub-goal moved from ahead to +-pi/4 (mean absolute map change over "
             "the mean map value, left / right share change, and how often the DQN's action changes).", ""]  # fmt: skip
    for run, f in figures.items():
        lines += [f"### {run}", "", "| action | all states | " + " | ".join(f"nearest obstacle {s}" for s in SIDES)
                  + " | " + " | ".join(f"decisive item {s}" for s in SIDES) + " |", "|---|" + "---|" * 7]  # fmt: skip
        for action, row in f["fig4"].items():
            near = [shares(row["by_obstacle_side"][s]) for s in SIDES] if "by_obstacle_side" in row else ["-"] * 3
            decisive = f.get("fig4_decisive_item", {}).get(action, {}).get("by_obstacle_side")
            item = [shares(decisive[s]) for s in SIDES] if decisive else ["-"] * 3
            lines.append(f"| {action} | {shares(row)} | " + " | ".join(near + item) + " |")
        lines += ["", "| sub-goal | map change | left share change | right share change | action changed |",
                  "|---|---:|---:|---:|---:|"]  # fmt: skip
        for label, x in f["fig5"].items():
            lines.append(f"| 0 -> {label} | {x['relative_mean_abs_difference']:.3f} | {x['left_share_change']:+.3f} | "
                         f"{x['right_share_change']:+.3f} | {x['action_changed']:.2f} |")  # fmt: skip
        lines.append("")
    return "\n".join(lines) + "\n"


def sanity_check(dqn: NavQNetwork, branch: AttentionBranch, env_cfg: dict, images: torch.Tensor,
                 subgoals: torch.Tensor, picks: torch.Tensor, cfg: ExplainJob) -> dict:  # fmt: skip
    """Spearman correlation between each method's maps and those of a randomised model: (a) the
    branch re-initialised; (b) the DQN trunk re-initialised and a branch retrained on its actions;
    VisualBackProp and Grad-CAM on the randomised-trunk DQN. Over the first ``sanity.states``
    states; the maps of the states ``picks`` are returned for the figure. The branch is re-initialised
    ``sanity.draws`` times (seeds ``seed + k``; the figure and the row's own numbers are the first draw's), and
    ``draws`` holds every draw's correlation. ``feature_mean`` correlates the trained and the first re-initialised
    branch's maps with the channel mean of the features they read."""
    s, seed = cfg.explain.sanity, cfg.seed
    n = min(s.states, len(images))
    images, subgoals = torch.cat([images[:n], images[picks]]), torch.cat([subgoals[:n], subgoals[picks]])
    random_dqn = with_random_trunk(dqn, seed).eval()
    dataset = collect_dataset(dqn, env_cfg, s.frames, cfg.explain.epsilon, seed + 500_000)
    with torch.no_grad():
        dataset["dqn_features"] = torch.cat([random_dqn.features(c["image"], c["subgoal_features"])
                                             for c in dataset.split(1024)])  # fmt: skip
        dataset["action_value"] = random_dqn.q_values(dataset["dqn_features"])
    train, val = split_by_episode(dataset, cfg.distill.val_fraction, seed)
    settings = OmegaConf.to_container(cfg.distill) | {"epochs": s.epochs, "milestones": list(s.milestones)}
    random_branch, history = train_branch(random_dqn, train, val, OmegaConf.create(settings), seed)
    tests = {
        "attention: branch randomised": ("attention", (dqn, branch), (dqn, reinitialised(branch, seed).eval())),
        "attention: DQN trunk randomised, branch retrained": ("attention", (dqn, branch), (random_dqn, random_branch)),
        "visual_backprop: DQN trunk randomised": ("visual_backprop", (dqn, None), (random_dqn, None)),
        "grad_cam: DQN trunk randomised": ("grad_cam", (dqn, None), (random_dqn, None)),
    }
    maps, result = {}, {"retrained_branch_agreement": history[-1]["val_agreement"], "tests": {}}
    for test, (method, original, randomised) in tests.items():
        maps[test] = [saliency_maps(make_saliency(method, *models, seed=seed), images, subgoals)[0]
                      for models in (original, randomised)]  # fmt: skip
        result["tests"][test] = rho_summary(spearman_per_map(maps[test][0][:n], maps[test][1][:n]))
    # one re-initialisation is one draw of a wide distribution: the branch test's |rho| over every draw
    trained = maps["attention: branch randomised"][0][:n]
    seeds = [seed + k for k in range(1, s.draws)]  # the first draw (seed) is the test's own row
    others = redrawn_branch_correlations(dqn, branch, trained, images[:n], subgoals[:n], seeds)
    per_draw = [result["tests"]["attention: branch randomised"], *map(rho_summary, others)]
    absolute = np.array([d["abs_spearman_mean"] for d in per_draw])
    result["tests"]["attention: branch randomised"]["draws"] = {
        "spearman_mean": [d["spearman_mean"] for d in per_draw], "abs_spearman_mean": absolute.tolist(),
        "abs_spearman_median": float(np.median(absolute)), "abs_spearman_min": float(absolute.min()),
        "abs_spearman_max": float(absolute.max())}  # fmt: skip
    feature_mean = feature_mean_maps(dqn, images[:n], subgoals[:n])  # what any branch inherits: where the trunk fires
    branches = zip(("trained", "re-initialised"), maps["attention: branch randomised"], strict=True)
    result["feature_mean"] = {which: rho_summary(spearman_per_map(m[:n], feature_mean)) for which, m in branches}
    return result | {"figure_pairs": {test: (a[n:].numpy(), b[n:].numpy()) for test, (a, b) in maps.items()}}


def rho_summary(rho: np.ndarray) -> dict:
    """Mean, median and mean absolute value of per-map Spearman correlations."""
    return {"spearman_mean": float(rho.mean()), "spearman_median": float(np.median(rho)),
            "abs_spearman_mean": float(np.abs(rho).mean()), "states": len(rho)}  # fmt: skip


def pooled_statistics(per_run: dict[str, dict], episodes: dict[str, np.ndarray], cfg: ExplainJob) -> tuple[dict, dict]:
    """Mean AUC with a 95 % interval per method, mode and score over all runs' states (whole
    episodes resampled within each run), and the paired comparison of the attention map with every
    other method (Wilcoxon on per-episode mean differences). ``episodes`` holds each run's episode
    id per state."""
    e = cfg.explain
    strata = np.concatenate([np.full(len(ids), i) for i, ids in enumerate(episodes.values())])
    clusters = unique_episodes(episodes)

    def pooled(method: str, mode: str) -> np.ndarray:
        return np.concatenate([r[method][mode]["auc"] for r in per_run.values()])

    modes = curve_names(per_run)
    intervals = score_intervals({m: {mode: pooled(m, mode) for mode in modes} for m in e.methods}, strata, clusters,
                                e.bootstrap)  # fmt: skip
    paired = {}
    for method in e.methods:
        if method != REFERENCE:
            paired[method] = {mode: {score: paired_comparison(pooled(REFERENCE, mode)[:, k],
                                                              pooled(method, mode)[:, k], strata, e.bootstrap, seed=k,
                                                              clusters=clusters)
                                     for k, score in enumerate(SCORES)} for mode in modes}  # fmt: skip
    return intervals, paired


def score_intervals(aucs: dict[str, dict[str, np.ndarray]], strata, clusters, n_boot: int) -> dict:
    """``{method: {mode: (N, len(SCORES)) AUCs}}`` -> the mean and bootstrap interval of every score."""
    return {method: {mode: {score: bootstrap_mean(values[:, k], strata, n_boot, seed=k, clusters=clusters)
                            for k, score in enumerate(SCORES)} for mode, values in by_mode.items()}
            for method, by_mode in aucs.items()}  # fmt: skip


def unique_episodes(episodes: dict[str, np.ndarray]) -> np.ndarray:
    """The runs' episode ids per state made unique across runs (each run's ids shifted past the last's)."""
    out, offset = [], 0
    for ids in episodes.values():
        ids = np.asarray(ids, dtype=np.int64)
        out.append(ids - ids.min() + offset)
        offset = int(out[-1].max()) + 1
    return np.concatenate(out)


def per_run_statistics(per_run: dict[str, dict], episodes: dict[str, np.ndarray], cfg: ExplainJob) -> tuple[dict, dict]:
    """Per run: mean AUC with its own episode-bootstrap interval; per method, mode and score: the
    spread of the run means across runs (their mean, standard deviation, min and max)."""
    e = cfg.explain
    modes = curve_names(per_run)
    by_run = {name: score_intervals({m: {mode: r[m][mode]["auc"] for mode in modes} for m in e.methods}, None,
                                    episodes[name], e.bootstrap)
              for name, r in per_run.items()}  # fmt: skip
    spread = {method: {mode: {score: run_spread([by_run[name][method][mode][score]["mean"] for name in per_run])
                              for score in SCORES} for mode in modes} for method in e.methods}  # fmt: skip
    return by_run, spread


def run_spread(means) -> dict:
    """The spread of one score's run means: their mean, standard deviation (0 for one run), min and max."""
    means = np.asarray(means, dtype=float)
    return {"mean_of_runs": float(means.mean()), "std": float(means.std(ddof=1)) if len(means) > 1 else 0.0,
            "min": float(means.min()), "max": float(means.max()), "runs": len(means)}  # fmt: skip


def target_check(intervals: dict, input_type: str) -> dict:
    """Per baseline and score: is the attention map's deletion AUC lower (to zeros, and to the
    in-distribution substrate) and its insertion AUC higher, with non-overlapping 95 % intervals?"""
    out, in_distribution = {}, in_distribution_deletion(input_type)
    for baseline in (b for b in TARGET_BASELINES if b in intervals):
        for score in ("dqn_accuracy", "dqn_probability"):
            ours, theirs = intervals[REFERENCE], intervals[baseline]
            out[f"{baseline}/{score}"] = {
                "deletion_lower": ours["deletion"][score]["high"] < theirs["deletion"][score]["low"],
                f"{in_distribution}_lower": ours[in_distribution][score]["high"]
                < theirs[in_distribution][score]["low"],
                "insertion_higher": ours["insertion"][score]["low"] > theirs["insertion"][score]["high"],
            }
    return out


def auc_table(intervals: dict, paired: dict, by_run: dict, spread: dict, seconds: dict, episodes: dict) -> str:
    def cell(x: dict) -> str:
        return f"{x['mean']:.3f} [{x['low']:.3f}, {x['high']:.3f}]"

    counts = ", ".join(f"{name} {len(np.unique(ids))}" for name, ids in episodes.items())
    lines = ["## AUC, mean over states [95 % bootstrap interval]", "",
             "Deletion: lower is better. Insertion: higher is better. Scored by the frozen DQN (accuracy = "
             "still picks its action; probability = softmax of its Q-values at that action) and by the branch.", "",
             "The intervals resample whole episodes within each run (cluster bootstrap; episodes per run: "
             f"{counts}); the paired tests' Wilcoxon p-values are over per-episode mean differences.", "",
             "| method | deletion, DQN accuracy | deletion, DQN probability | insertion, DQN accuracy | "
             "insertion, DQN probability | deletion, branch accuracy | insertion, branch accuracy | s per map |",
             "|---|---|---|---|---|---|---|---:|"]  # fmt: skip
    for method, iv in intervals.items():
        cells = [cell(iv[m][s]) for m, s in [("deletion", "dqn_accuracy"), ("deletion", "dqn_probability"),
                 ("insertion", "dqn_accuracy"), ("insertion", "dqn_probability"), ("deletion", "branch_accuracy"),
                 ("insertion", "branch_accuracy")]]  # fmt: skip
        lines.append(f"| {method} | " + " | ".join(cells) + f" | {seconds[method]:.4f} |")
    deletions = [mode for mode in next(iter(intervals.values())) if CURVES[mode][0] == "deletion"]
    lines += ["", "## Deletion by substrate, DQN probability (lower is better)", "",
              "Zeros are no class at all for semantic input and black for depth and rgb, values the DQN never saw; a "
              "blur, and for semantic input the floor class (deleting obstacles), stay closer to its inputs.", "",
              "| method | " + " | ".join(f"to {CURVES[m][1]}" for m in deletions) + " |",
              "|---|" + "---|" * len(deletions)]  # fmt: skip
    for method, iv in intervals.items():
        lines.append(f"| {method} | " + " | ".join(cell(iv[m]["dqn_probability"]) for m in deletions) + " |")
    lines += ["", f"## Paired: {REFERENCE} minus baseline, same states (mean [95 % interval], Wilcoxon p over "
              "episodes)", "",
              "| baseline | deletion, DQN accuracy | deletion, DQN probability | insertion, DQN accuracy | "
              "insertion, DQN probability | " + " | ".join(f"deletion to {CURVES[m][1]}, DQN probability"
                                                           for m in deletions[1:]) + " |",
              "|---|---|---|---|---|" + "---|" * len(deletions[1:])]  # fmt: skip
    for method, by_mode in paired.items():
        cells = []
        for mode, score in [("deletion", "dqn_accuracy"), ("deletion", "dqn_probability"),
                            ("insertion", "dqn_accuracy"), ("insertion", "dqn_probability"),
                            *[(m, "dqn_probability") for m in deletions[1:]]]:  # fmt: skip
            d = by_mode[mode][score]
            p = "n/a" if d["wilcoxon_p"] is None else f"{d['wilcoxon_p']:.1e}"
            cells.append(f"{d['mean_difference']:+.3f} [{d['low']:+.3f}, {d['high']:+.3f}], p={p}")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    lines += ["", "## Per run: mean AUC [95 % episode-bootstrap interval], DQN probability", "",
              "| method | mode | " + " | ".join(by_run) + " | across runs: mean (std) [min, max] |",
              "|---|---|" + "---|" * len(by_run) + "---|"]  # fmt: skip
    for method in intervals:
        for mode in intervals[method]:
            cells = [cell(r[method][mode]["dqn_probability"]) for r in by_run.values()]
            x = spread[method][mode]["dqn_probability"]
            lines.append(
                f"| {method} | {mode} | "
                + " | ".join(cells)
                + f" | {x['mean_of_runs']:.3f} ({x['std']:.3f}) [{x['min']:.3f}, {x['max']:.3f}] |"
            )
    lines += [
        "",
        "## Across runs, deletion, DQN accuracy: mean of the run means (std) [min, max]",
        "",
        "| method | " + " | ".join(by_run) + " | across runs |",
        "|---|" + "---|" * len(by_run) + "---|",
    ]
    for method in intervals:
        cells = [cell(r[method]["deletion"]["dqn_accuracy"]) for r in by_run.values()]
        x = spread[method]["deletion"]["dqn_accuracy"]
        lines.append(
            f"| {method} | "
            + " | ".join(cells)
            + f" | {x['mean_of_runs']:.3f} ({x['std']:.3f}) [{x['min']:.3f}, {x['max']:.3f}] |"
        )
    return "\n".join(lines) + "\n"


def ground_truth_across_runs(ground_truth: dict) -> dict:
    """Over the runs with decisive rows, per method scored in all of them: the spread of the run means of pointing and
    deletion to the counterfactual (:func:`run_spread`), and per baseline in how many runs attention beats it with the
    intervals apart (``ground_truth_target``): the seed-to-seed view of one recipe's explanations."""
    scored = [r for r in ground_truth.values() if r["methods"]]
    if not scored:
        return {"runs": 0, "methods": {}, "target_runs": {}}
    methods = [m for m in scored[0]["methods"] if all(m in r["methods"] for r in scored)]
    spread = {m: {score: run_spread([r["methods"][m][score]["mean"] for r in scored]) for score in GROUND_TRUTH_SCORES}
              for m in methods}  # fmt: skip
    target_runs = {baseline: {test: sum(bool(r["target"][baseline][test]) for r in scored)
                              for test in ("pointing_higher", "deletion_lower")}
                   for baseline in scored[0]["target"] if all(baseline in r["target"] for r in scored)}  # fmt: skip
    return {"runs": len(scored), "methods": spread, "target_runs": target_runs}


def ground_truth_table(ground_truth: dict) -> str:
    def cell(x: dict, digits: int = 3) -> str:
        return f"{x['mean']:.{digits}f} [{x['low']:.{digits}f}, {x['high']:.{digits}f}]"

    def shares(x: dict) -> str:
        return " / ".join(f"{v:.2f}" for v in x.values())

    def paired(x: dict) -> str:
        p = "n/a" if x["wilcoxon_p"] is None else f"{x['wilcoxon_p']:.1e}"
        return f"{x['mean_difference']:+.3f} [{x['low']:+.3f}, {x['high']:+.3f}], p={p}"

    lines = ["## Ground truth: decisive clutter items (counterfactual renders)", "",
             "A state is decisive when rendering the same pose without one clutter item changes the DQN's greedy "
             "action; the item's pixels are then the cause. Pointing: the map's maximum on the item (dilated); mass "
             "ratio: the map's share of mass on the item over the item's share of pixels (1 = even spread); among "
             "obstacles: the same ratio within the furniture pixels (1 = every obstacle alike; the share of rows with "
             "other furniture in view is in the heading); deletion "
             "to counterfactual: AUC of the DQN's probability of its action while pixels move to the render without "
             "the item (lower is better); class mass: the map's share of mass on the floor / wall / furniture pixels "
             "(the pixels' own shares in the heading). Intervals resample whole episodes; paired columns are "
             "attention minus the method (Wilcoxon over episodes).", ""]  # fmt: skip
    for run, r in ground_truth.items():
        c = r["counts"]
        pixels = (
            f"; pixels {shares(c['class_pixels'])}; other furniture in view in "
            f"{c['other_obstacles_in_view']:.2f} of the rows"
            if "class_pixels" in c
            else ""
        )  # none without rows
        lines += [f"### {run}: {c['rows']} decisive (state, item) rows from {c['episodes']} episodes; the item was "
                  f"decisive in {c['decisive']} of {c['with_clutter_in_view']} states with clutter in view "
                  f"({c['decisive_share']:.2f}){pixels}",
                  "", "| method | pointing | mass ratio | among obstacles | deletion to counterfactual | class mass "
                  "(floor / wall / furniture) | attention - method: pointing | attention - method: among obstacles | "
                  "attention - method: deletion |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
        if not r["methods"]:
            lines.append("| (no decisive states: the agent's action does not depend on the clutter it sees) "
                         "| | | | | | | | |")  # fmt: skip
        for method, m in r["methods"].items():
            versus = m.get("paired_with_" + REFERENCE)
            extra = ([paired(versus[k]) for k in ("pointing", "obstacle_ratio", "deletion_to_counterfactual")]
                     if versus else ["", "", ""])  # fmt: skip
            lines.append(f"| {method} | {cell(m['pointing'])} | {cell(m['mass_ratio'], 2)} | "
                         f"{cell(m['obstacle_ratio'], 2)} | {cell(m['deletion_to_counterfactual'])} | "
                         f"{shares(m['class_mass'])} | " + " | ".join(extra) + " |")  # fmt: skip
        lines.append("")
    across = ground_truth_across_runs(ground_truth)
    if across["runs"] > 1:
        n = across["runs"]
        lines += [f"### Across the {n} runs: mean of the run means (std) [min, max]", "",
                  "| method | pointing | deletion to counterfactual |", "|---|---|---|"]  # fmt: skip
        for method, m in across["methods"].items():
            lines.append(f"| {method} | " + " | ".join(
                f"{x['mean_of_runs']:.3f} ({x['std']:.3f}) [{x['min']:.3f}, {x['max']:.3f}]"
                for x in (m["pointing"], m["deletion_to_counterfactual"])) + " |")  # fmt: skip
        lines += ["", f"Runs (of {n}) in which attention points more often than the baseline, and deletes toward the "
                  "counterfactual faster, with the 95 % intervals apart:", "",
                  "| baseline | pointing higher | deletion lower |", "|---|---:|---:|"]  # fmt: skip
        for baseline, wins in across["target_runs"].items():
            lines.append(f"| {baseline} | {wins['pointing_higher']} | {wins['deletion_lower']} |")
        lines.append("")
    return "\n".join(lines) + "\n"


def sanity_table(sanity: dict) -> str:
    lines = ["## Sanity check: Spearman correlation of maps with those of a randomised model", "",
             "A faithful method loses the correlation (|rho| near 0) when the model it explains is randomised; "
             "a strongly negative rho is an inverted ranking, not a lost one.", "",
             "| run | test | mean rho | median rho | mean abs rho | mean abs rho over draws: median (range) | states |",
             "|---|---|---:|---:|---:|---:|---:|"]  # fmt: skip
    for run, result in sanity.items():
        for test, r in result["tests"].items():
            d = r.get("draws")
            over_draws = (f"{d['abs_spearman_median']:.3f} ({d['abs_spearman_min']:.3f}-{d['abs_spearman_max']:.3f}, "
                          f"{len(d['abs_spearman_mean'])} draws)" if d else "-")  # fmt: skip
            lines.append(
                f"| {run} | {test} | {r['spearman_mean']:.3f} | {r['spearman_median']:.3f} | "
                f"{r['abs_spearman_mean']:.3f} | {over_draws} | {r['states']} |"
            )
    lines += ["", "Validation agreement of the branch retrained on the randomised-trunk DQN: " + ", ".join(
        f"{run} {r['retrained_branch_agreement']:.3f}" for run, r in sanity.items())]  # fmt: skip
    lines += ["", "What a branch inherits from its input: mean |rho| of the attention map with the channel mean of the "
              "DQN features the branch reads (no branch at all), for the trained and the re-initialised branch: " +
              ", ".join(f"{run} {r['feature_mean']['trained']['abs_spearman_mean']:.3f} and "
                        f"{r['feature_mean']['re-initialised']['abs_spearman_mean']:.3f}" for run, r in sanity.items()
                        if "feature_mean" in r)]  # fmt: skip
    return "\n".join(lines) + "\n"


def explain(cfg: ExplainJob, run_dir: Path) -> dict:
    """The explanation-quality study of ``cfg.runs`` into ``run_dir``; returns what ``explain.json`` holds."""
    torch.set_num_threads(cfg.torch_threads)
    e = cfg.explain
    per_run, sanity, meta, episodes, ground_truth, figures = {}, {}, {}, {}, {}, {}
    for name, run in cfg.runs.items():
        dqn, train_cfg = load_one_frame_dqn(run["dqn"])
        dqn.requires_grad_(False)
        branch = load_branch(run["branch"], dqn)
        env_cfg = deployed_env(train_cfg)
        states = spread_states(dqn, env_cfg, e, cfg.seed)
        images, subgoals = states["image"], states["subgoal_features"]
        episodes[name] = states["collector", "traj_ids"].numpy()
        per_run[name] = faithfulness_of_run(dqn, branch, images, subgoals, cfg, env_cfg)
        picks = sweep_picks(states["collector", "traj_ids"], e.examples)
        actions = [ACTION_NAMES[a] for a in dqn(images[picks], subgoals[picks]).argmax(-1)]
        save_saliency_grid(run_dir / name / "examples.png", images[picks].numpy(),
                           {m: r["maps"][picks].numpy() for m, r in per_run[name].items()}, actions,
                           env_cfg["input"])  # fmt: skip
        sanity[name] = sanity_check(dqn, branch, env_cfg, images, subgoals, picks, cfg)
        pairs = sanity[name].pop("figure_pairs")
        save_sanity_maps(
            run_dir / name / "sanity.png",
            images[picks].numpy(),
            pairs,
            {t: r["spearman_mean"] for t, r in sanity[name]["tests"].items()},
            env_cfg["input"],
        )
        truth, truth_maps, ground_truth[name] = ground_truth_of_run(dqn, branch, env_cfg, cfg)
        if truth_maps:
            shown = sweep_picks(torch.as_tensor(truth.episodes), e.examples)
            save_saliency_grid(run_dir / name / "decisive_examples.png", truth.images[shown].numpy(),
                               {m: maps[shown].numpy() for m, maps in truth_maps.items()},
                               [ACTION_NAMES[a] for a in truth.actions[shown]], env_cfg["input"],
                               outlines=truth.masks[shown].numpy())  # fmt: skip
        figures[name] = paper_figures_of_run(dqn, branch, images, subgoals, per_run[name][REFERENCE]["maps"], truth,
                                             truth_maps.get(REFERENCE), env_cfg, cfg, run_dir / name)  # fmt: skip
        meta[name] = {"dqn": str(run["dqn"]), "branch": str(run["branch"]), "input": env_cfg["input"],
                      "states": len(images), "episodes": len(np.unique(episodes[name]))}  # fmt: skip

    intervals, paired = pooled_statistics(per_run, episodes, cfg)
    by_run, spread = per_run_statistics(per_run, episodes, cfg)
    seconds = {m: float(np.mean([r[m]["seconds_per_map"] for r in per_run.values()])) for m in e.methods}
    modes = curve_names(per_run)
    for mode in modes:
        mean_curves = {m: np.mean([r[m][mode]["mean_curve"] for r in per_run.values()], 0) for m in e.methods}
        aucs = {m: np.array([intervals[m][mode][s]["mean"] for s in SCORES]) for m in e.methods}
        save_causal_curves(
            run_dir / f"{mode}.png",
            {m: c[:, :2] for m, c in mean_curves.items()},
            {m: a[:2] for m, a in aucs.items()},
            CURVES[mode][0],
            ["DQN accuracy", "DQN probability"],
            CURVES[mode][1],
        )
    result = {
        "runs": meta, "scores": SCORES, "auc": intervals, "paired_with_attention": paired,
        "auc_per_run": by_run, "auc_across_runs": spread,
        "target": target_check(intervals, meta[next(iter(meta))]["input"]), "ground_truth": ground_truth,
        "ground_truth_across_runs": ground_truth_across_runs(ground_truth),
        "paper_figures": figures, "sanity": sanity, "seconds_per_map": seconds,
        "mean_curves": {m: {mode: np.mean([r[m][mode]["mean_curve"] for r in per_run.values()], 0).tolist()
                            for mode in modes} for m in e.methods},
        "config": cfg.to_dict(),
    }  # fmt: skip
    table = auc_table(intervals, paired, by_run, spread, seconds, episodes)
    write_text_atomic(
        run_dir / "auc.md",
        "\n".join([table, ground_truth_table(ground_truth), paper_figures_table(figures), sanity_table(sanity)]),
    )
    write_text_atomic(run_dir / "explain.json", json.dumps(result, indent=2))
    return result
