"""``python -m abn_torchrl.explain`` end to end at a small size, and its config checks."""

from __future__ import annotations

import json

import imageio.v2 as imageio
import numpy as np
import pytest
import torch

from abn_torchrl.app import check_config
from abn_torchrl.config import ConfigError
from abn_torchrl.explain.__main__ import validate
from abn_torchrl.explain.quality import (
    CURVES,
    SCORES,
    ExplainJob,
    curve_substrates,
    explain,
    faithfulness_of_run,
    ground_truth_across_runs,
    ground_truth_table,
)
from abn_torchrl.explain.saliency import METHODS
from abn_torchrl.transforms.segmentation import class_image

SMALL = ["explain.states=40", "explain.collected_frames=200", "explain.max_states_per_episode=10",
         "explain.step=32", "explain.bootstrap=50", "explain.examples=3",
         "explain.smoothgrad_samples=2", "explain.ig_steps=4", "explain.perturbation_stride=8",
         "explain.sanity.states=20", "explain.sanity.draws=3", "explain.sanity.frames=100", "explain.sanity.epochs=2",
         "explain.sanity.milestones=[1]", "explain.ground_truth.states=12", "explain.ground_truth.max_episodes=6",
         "explain.ground_truth.max_per_episode=4"]  # fmt: skip


@pytest.mark.parametrize("frames", [1, 4])
def test_the_substrates_have_the_images_shape_and_floor_fills_every_frame(frames):
    images = torch.rand(5, 3 * frames, 8, 8)
    substrates = curve_substrates(images, {"input": "semantic", "semantic_encoding": "onehot"})
    assert {name: source.shape for name, (_, source) in substrates.items()} == dict.fromkeys(CURVES, images.shape)
    floor = substrates["deletion_floor"][1]
    torch.testing.assert_close(floor, class_image("floor", (5, 8, 8), "onehot").repeat(1, frames, 1, 1))
    assert "deletion_floor" not in curve_substrates(images[:, :3], {"input": "rgb"})


def runs(tiny_dqn_run, tiny_distill_run) -> list[str]:
    branch = tiny_distill_run[0] / "checkpoints" / "attention_branch.pt"
    return ["~runs", f"+runs.a.dqn={tiny_dqn_run}", f"+runs.a.branch={branch}",
            f"+runs.b.dqn={tiny_dqn_run}", f"+runs.b.branch={branch}"]  # fmt: skip


def test_the_episodes_of_a_dqn_trained_with_a_collision_margin_run_at_its_true_radius(
    compose_config, margin_dqn, tiny_distill_run, tmp_path, stop_at_env
):
    branch = tiny_distill_run[0] / "checkpoints" / "attention_branch.pt"
    collected, stop = stop_at_env("abn_torchrl.explain.quality.spread_states")
    cfg = compose_config("explain", ["~runs", f"+runs.a.dqn={margin_dqn}", f"+runs.a.branch={branch}", *SMALL])
    with pytest.raises(stop):
        explain(ExplainJob.from_config(cfg), tmp_path)
    assert collected[0]["collision_margin"] == 0.0


@pytest.mark.slow
def test_report_has_every_method_interval_test_and_figure(compose_config, tiny_dqn_run, tiny_distill_run, tmp_path):
    cfg = compose_config("explain", runs(tiny_dqn_run, tiny_distill_run) + SMALL)
    check_config(cfg, validate)
    explain(ExplainJob.from_config(cfg), tmp_path)
    saved = json.loads((tmp_path / "explain.json").read_text())
    assert set(saved["auc"]) == set(METHODS) and set(saved["paired_with_attention"]) == set(METHODS) - {"attention"}
    for method in METHODS:
        for mode in ("deletion", "insertion"):
            for score in SCORES:
                interval = saved["auc"][method][mode][score]
                assert 0 <= interval["low"] <= interval["mean"] <= interval["high"] <= 1
            curve = np.array(saved["mean_curves"][method][mode])
            assert curve.shape == (16 * 16 // 32 + 1, 4)
        assert saved["seconds_per_map"][method] >= 0
    deletion, insertion = (np.array(saved["mean_curves"]["attention"][mode]) for mode in ("deletion", "insertion"))
    assert deletion[0][0] == 1.0 and deletion[0][2] == 1.0  # unperturbed: both keep their own decision
    np.testing.assert_allclose(deletion[0], insertion[-1], atol=1e-6)  # deletion starts, insertion ends at the images
    assert not np.array_equal(insertion[0], insertion[-1])  # and insertion starts elsewhere: at the blurred images
    assert saved["runs"]["a"]["states"] == 40 and set(saved["sanity"]) == {"a", "b"}
    assert 4 <= saved["runs"]["a"]["episodes"] <= 40  # at most 10 states from one episode
    sanity = saved["sanity"]["a"]
    for test in [*sanity["tests"].values(), *sanity["feature_mean"].values()]:
        assert -1 <= test["spearman_mean"] <= 1 and test["states"] == 20
        assert abs(test["spearman_mean"]) <= test["abs_spearman_mean"] <= 1
    assert set(sanity["feature_mean"]) == {"trained", "re-initialised"}
    draws = sanity["tests"]["attention: branch randomised"]["draws"]
    assert len(draws["abs_spearman_mean"]) == 3 and len(set(draws["abs_spearman_mean"])) > 1  # three other branches
    assert draws["abs_spearman_mean"][0] == sanity["tests"]["attention: branch randomised"]["abs_spearman_mean"]
    assert draws["abs_spearman_min"] <= draws["abs_spearman_median"] <= draws["abs_spearman_max"]
    for method in METHODS:
        runs_means = [saved["auc_per_run"][r][method]["deletion"]["dqn_probability"] for r in ("a", "b")]
        assert all(x["low"] <= x["mean"] <= x["high"] for x in runs_means)
        spread = saved["auc_across_runs"][method]["deletion"]["dqn_probability"]
        assert spread["min"] <= spread["mean_of_runs"] <= spread["max"] and spread["runs"] == 2
        assert spread["mean_of_runs"] == pytest.approx(np.mean([x["mean"] for x in runs_means]))
    for run in ("a", "b"):
        truth = saved["ground_truth"][run]
        counts = truth["counts"]
        assert counts["decisive"] <= counts["with_clutter_in_view"] <= counts["visited"]
        assert counts["rows"] <= min(12, 4 * counts["episodes"])
        if counts["rows"] >= 2:
            assert set(truth["methods"]) == {*METHODS, "nearest_obstacle"}
            for method, scores in truth["methods"].items():
                assert 0 <= scores["pointing"]["low"] <= scores["pointing"]["high"] <= 1
                assert 0 <= scores["deletion_to_counterfactual"]["mean"] <= 1
                assert ("paired_with_attention" in scores) == (method != "attention")
            assert (tmp_path / run / "decisive_examples.png").stat().st_size > 0
    scored = [run for run in ("a", "b") if saved["ground_truth"][run]["methods"]]
    assert saved["ground_truth_across_runs"]["runs"] == len(scored)
    table = (tmp_path / "auc.md").read_text()
    assert "Ground truth: decisive clutter items" in table and "Deletion by substrate" in table
    assert ("### Across the 2 runs" in table) == (len(scored) == 2)
    assert "The paper's figures as numbers" in table and "0 -> +pi/4" in table
    assert set(saved["paper_figures"]["a"]["fig5"]) == {"+pi/4", "-pi/4"}
    assert sum(row["count"] for row in saved["paper_figures"]["a"]["fig4"].values()) == 40
    assert set(saved["auc"]["attention"]) == {"deletion", "insertion", "deletion_blur", "deletion_floor"}
    assert all("deletion_floor_lower" in check for check in saved["target"].values())
    assert all(f"| {m} |" in table for m in METHODS) and "Wilcoxon" in table and "Sanity check" in table
    assert "episodes per run" in table and "across runs" in table and "mean abs rho" in table
    for png in (
        "deletion.png",
        "insertion.png",
        "deletion_floor.png",
        "a/examples.png",
        "a/sanity.png",
        "a/per_action_average.png",
    ):
        image = imageio.imread(tmp_path / png)
        assert image.shape[0] > 100 and np.std(image) > 0


def test_the_ground_truth_across_runs_spreads_the_run_means_and_counts_the_runs_attention_wins():
    def run(attention: float, random: float, wins: bool) -> dict:
        score = {name: {"pointing": {"mean": value, "low": value, "high": value},
                        "deletion_to_counterfactual": {"mean": 1 - value, "low": 1 - value, "high": 1 - value}}
                 for name, value in (("attention", attention), ("random", random))}  # fmt: skip
        return {"counts": {"rows": 10, "episodes": 4, "decisive": 10, "with_clutter_in_view": 20, "visited": 40,
                           "decisive_share": 0.5},
                "methods": {name: m | {"mass_ratio": m["pointing"], "obstacle_ratio": m["pointing"],
                                       "class_mass": {"floor": 1.0, "wall": 0.0, "furniture": 0.0}}
                            for name, m in score.items()},
                "target": {"random": {"pointing_higher": wins, "deletion_lower": True}}}  # fmt: skip

    empty = {"counts": {"rows": 0, "episodes": 0, "decisive": 0, "with_clutter_in_view": 3, "visited": 40,
                        "decisive_share": 0.0}, "methods": {}, "target": {}}  # fmt: skip
    truth = {"x": run(0.2, 0.1, True), "y": run(0.4, 0.1, False), "blind": empty}
    across = ground_truth_across_runs(truth)
    assert across["runs"] == 2  # the run without decisive rows takes no part
    pointing = across["methods"]["attention"]["pointing"]
    assert pointing["mean_of_runs"] == pytest.approx(0.3)
    assert pointing["std"] == pytest.approx(np.std([0.2, 0.4], ddof=1))
    assert (pointing["min"], pointing["max"]) == (0.2, 0.4)
    assert across["methods"]["random"]["deletion_to_counterfactual"]["mean_of_runs"] == pytest.approx(0.9)
    assert across["target_runs"] == {"random": {"pointing_higher": 1, "deletion_lower": 2}}
    table = ground_truth_table(truth)
    assert "### Across the 2 runs" in table and "| attention | 0.300 (0.141) [0.200, 0.400] | 0.700 (0.141)" in table
    assert "| random | 1 | 2 |" in table
    assert "Across the" not in ground_truth_table({"x": truth["x"], "blind": empty})


class RegionDQN(torch.nn.Module):
    """A toy DQN whose Q-values read only one 4 x 4 image patch: forward wins while the patch is bright."""

    def features(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        return torch.nn.functional.avg_pool2d(image, 4)  # the patch is feature cell (1, 2)

    def q_values(self, features: torch.Tensor) -> torch.Tensor:
        patch = features[:, :, 1, 2].mean(1)
        return torch.stack([8 * patch, torch.full_like(patch, 4.0), torch.zeros_like(patch)], -1)

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        return self.q_values(self.features(image, subgoal))


class PatchBranch(torch.nn.Module):
    """A toy attention branch whose every action map marks the patch the DQN reads."""

    def forward(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        maps = torch.zeros(len(features), 3, 4, 4)
        maps[:, :, 1, 2] = 1.0
        return maps.mean((-2, -1)), maps


def test_deleting_the_attended_pixels_drops_the_dqns_score_and_inserting_them_raises_it(compose_config):
    cfg = compose_config("explain", ["explain.methods=[attention,random]", "explain.step=8"])
    images = 0.5 * torch.rand(12, 3, 16, 16, generator=torch.Generator().manual_seed(0))  # dim but for the patch
    images[:, :, 4:8, 8:12] = 1.0
    results = faithfulness_of_run(
        RegionDQN(), PatchBranch(), images, torch.zeros(12, 2), ExplainJob.from_config(cfg), {"input": "semantic"}
    )
    dqn_probability = SCORES.index("dqn_probability")
    auc = {(m, mode): results[m][mode]["auc"][:, dqn_probability].mean() for m in ("attention", "random")
           for mode in ("deletion", "insertion", "deletion_floor")}  # fmt: skip
    assert auc["attention", "deletion"] < auc["random", "deletion"] - 0.2
    assert auc["attention", "deletion_floor"] < auc["random", "deletion_floor"] - 0.2  # to the floor class: 1/3 bright
    assert auc["attention", "insertion"] > auc["random", "insertion"] + 0.15
    curve = results["attention"]["insertion"]["mean_curve"][:, dqn_probability]
    assert curve[0] < 0.5 < curve[-1]  # insertion rises from the blurred images


BAD = [("explain.step=0", "explain.step"), ("explain.methods=[attention,lime]", "explain.methods"),
       ("explain.methods=[random]", "must include 'attention'"), ("explain.temperature=0", "explain.temperature"),
       ("explain.collected_frames=700", "explain.collected_frames"),
       ("explain.states=5000", "explain.collected_frames"),
       ("explain.max_states_per_episode=0", "explain.max_states_per_episode"),
       ("explain.sanity.epochs=0", "explain.sanity.epochs"),
       ("explain.sanity.draws=0", "explain.sanity.draws"),
       ("explain.sanity.frames=700", "explain.sanity.frames"),
       ("explain.ground_truth.states=1", "explain.ground_truth.states"),
       ("explain.ground_truth.dilation=-1", "explain.ground_truth.dilation"),
       ("explain.ground_truth.max_distance_m=0", "explain.ground_truth.max_distance_m"),
       ("explain.sanity.milestones=[22,15]", "explain.sanity.milestones"),
       ("explain.sanity.milestones=[15,30]", "explain.sanity.milestones"),
       ("explain.perturbation_blur_sigma=0", "explain.perturbation_blur_sigma"),
       ("distill.lr=0", "distill.lr"), ("distill.val_fraction=1", "distill.val_fraction"),
       ("runs.seed1.dqn=missing.pt", "runs.seed1.dqn"),
       ("+runs.other.dqn=checkpoints/dqn_rgb.pt", "runs.other.branch is missing"),
       ("+runs.other={dqn: checkpoints/dqn_rgb.pt, branch: checkpoints/attention_rgb.pt}",
        "share one input type")]  # fmt: skip


@pytest.mark.parametrize(("override", "key"), BAD)
def test_bad_explain_configs_fail_fast(compose_config, override, key):
    with pytest.raises(ConfigError, match=key):
        check_config(compose_config("explain", [override]), validate)


def test_default_runs_are_the_three_semantic_seeds(compose_config):
    cfg = compose_config("explain", [])
    assert list(cfg.runs) == ["seed0", "seed1", "seed2"]
    check_config(cfg, validate)
