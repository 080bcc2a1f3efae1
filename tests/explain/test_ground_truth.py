"""Ground truth from counterfactual renders: decisive clutter items, the pointing game and the mass ratio."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torch import nn

from abn_torchrl.explain.ground_truth import (
    DecisiveStates,
    class_mass,
    collect_decisive_states,
    mass_ratios,
    obstacle_ratios,
    pointing_hits,
    score_methods,
)
from abn_torchrl.explain.quality import ground_truth_of_run
from abn_torchrl.explain.saliency import METHODS
from abn_torchrl.modules import AttentionBranch, NavQNetwork
from abn_torchrl.scene.renderer import SEMANTIC_CLASSES

ENV = {"input": "semantic", "layout": ["empty_room"], "image_size": 32, "max_steps": 40, "planner_min_iterations": 200,
       "camera_fov_deg": 120.0, "clutter": {"min_count": 2, "max_count": 3, "blocking": 1}}  # fmt: skip
FLOOR, FURNITURE = SEMANTIC_CLASSES.index("floor"), SEMANTIC_CLASSES.index("furniture")  # one-hot channels


class CentreFurniture(nn.Module):
    """Turns left while furniture covers the centre columns, else drives: its decision has a known cause."""

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        centre = image[..., FURNITURE, :, 12:20].sum((-1, -2))
        blocked = (centre > 0).float()
        return torch.stack([1 - blocked, blocked, torch.zeros_like(blocked)], dim=-1)


class Blind(nn.Module):
    """Turns left on the spot whatever it sees."""

    def forward(self, image: torch.Tensor, subgoal: torch.Tensor) -> torch.Tensor:
        return torch.tensor([0.0, 1.0, 0.0]).expand(*image.shape[:-3], 3)


def test_a_decisive_item_is_what_the_decision_rests_on():
    dqn = CentreFurniture()
    states = collect_decisive_states(dqn, ENV, 6, seed=2000000, epsilon=0.0, max_per_episode=3, max_episodes=30)
    assert len(states) == 6 and states.decisive <= states.candidates <= states.visited
    assert 0 < states.decisive_share <= 1
    assert all(n <= 3 for n in np.unique(states.episodes, return_counts=True)[1])
    for image, subgoal, mask, action in zip(states.images, states.subgoals, states.masks, states.actions, strict=True):
        assert action == 1 == int(dqn(image, subgoal).argmax())  # the greedy action, which the item caused
        assert mask.any() and image[FURNITURE][mask].all()  # the item is on screen as furniture
        erased = image.clone()
        erased[FURNITURE][mask] = 0
        # the item's pixels alone decide: with them gone no furniture is left in the centre columns
        assert not erased[FURNITURE, :, 12:20].any()
    assert all(int(dqn(image, s).argmax()) == 0 for image, s in zip(states.without_item, states.subgoals, strict=True))


def test_an_agent_that_never_looks_has_no_decisive_states():
    states = collect_decisive_states(Blind(), ENV, 4, seed=2000000, epsilon=0.0, max_distance_m=4.0, max_episodes=2)
    assert len(states) == 0 and states.decisive == 0 < states.candidates and states.decisive_share == 0.0


def test_pointing_and_mass_ratio_on_hand_made_maps():
    masks = torch.zeros(3, 10, 10, dtype=torch.bool)
    masks[:, 2:4, 2:4] = True  # 4 of 100 pixels
    on_item = masks.float()
    far = torch.zeros(3, 10, 10)
    far[:, 9, 9] = 1.0
    constant = torch.ones(3, 10, 10)
    np.testing.assert_allclose(pointing_hits(on_item, masks, dilation=0), 1.0)
    np.testing.assert_allclose(pointing_hits(far, masks, dilation=2), 0.0)
    np.testing.assert_allclose(pointing_hits(constant, masks, dilation=0), 0.04)  # ties: the item's share
    np.testing.assert_allclose(pointing_hits(constant, masks, dilation=2), 0.36)  # grown to 6 x 6
    np.testing.assert_allclose(mass_ratios(on_item, masks), 25.0)
    np.testing.assert_allclose(mass_ratios(far, masks), 0.0)
    np.testing.assert_allclose(mass_ratios(constant, masks), 1.0)


def test_scores_rank_a_map_on_the_item_above_random():
    generator = torch.Generator().manual_seed(0)
    n = 40
    masks = torch.zeros(n, 16, 16, dtype=torch.bool)
    for i in range(n):
        r, c = torch.randint(0, 12, (2,), generator=generator)
        masks[i, r : r + 4, c : c + 4] = True
    images = torch.zeros(n, 3, 16, 16)
    states = DecisiveStates(images, images, torch.zeros(n, 2), masks, masks.to(torch.uint8) * FURNITURE,
                            torch.zeros(n), np.arange(n) // 4,
                            visited=n, candidates=n, decisive=n)  # fmt: skip
    maps = {"oracle": masks.float() + 0.01 * torch.rand(n, 16, 16, generator=generator),
            "random": torch.rand(n, 16, 16, generator=generator)}  # fmt: skip
    result = score_methods(maps, states, "oracle", n_boot=200)
    assert result["oracle"]["pointing"]["mean"] == 1.0 and result["random"]["pointing"]["high"] < 0.5
    assert result["random"]["mass_ratio"]["low"] < 1.0 < result["random"]["mass_ratio"]["high"] + 0.2
    paired = result["random"]["paired_with_oracle"]["mass_ratio"]
    assert paired["low"] > 0 and paired["wilcoxon_p"] < 0.01
    # the item is the only furniture: the oracle's mass is on furniture, random's spread like the pixels
    assert result["oracle"]["class_mass"]["furniture"] > 0.9 > 0.1 > result["oracle"]["class_mass"]["floor"]
    assert abs(result["random"]["class_mass"]["furniture"] - masks.float().mean()) < 0.02


def test_ratio_among_obstacles_asks_for_the_item_not_for_any_obstacle():
    classes = torch.zeros(3, 4, 4, dtype=torch.uint8)
    classes[:, :, 2:] = FURNITURE  # columns 2-3 furniture; the item is column 3
    masks = torch.zeros(3, 4, 4, dtype=torch.bool)
    masks[:, :, 3] = True
    maps = torch.zeros(3, 4, 4)
    maps[0, :, 3] = 1.0  # on the item only
    maps[1, :, 2:] = 1.0  # on every obstacle alike
    maps[2, :, 0] = 1.0  # on the floor only: no preference among obstacles
    np.testing.assert_allclose(obstacle_ratios(maps, masks, classes), [2.0, 1.0, 1.0])
    np.testing.assert_allclose(mass_ratios(maps, masks), [4.0, 2.0, 0.0])  # unlike the plain mass ratio
    classes[:, :, 2] = FLOOR  # the item is all the furniture in view: 1 whatever the map
    np.testing.assert_allclose(obstacle_ratios(maps, masks, classes), [1.0, 1.0, 1.0])


def test_class_mass_is_each_class_share_of_the_map():
    classes = torch.zeros(2, 4, 4, dtype=torch.uint8)
    classes[:, :, 2:] = FURNITURE  # right half furniture, left half floor
    maps = torch.zeros(2, 4, 4)
    maps[0, :, 3] = 1.0  # all on furniture
    maps[1] = 5.0  # constant: the pixels' shares
    shares = class_mass(maps, classes)
    assert shares == pytest.approx({"floor": 0.25, "wall": 0.0, "furniture": 0.75})


def centre_furniture_network() -> NavQNetwork:
    """A real NavQNetwork (32 x 32 input) with weights set by hand: Q(turn left) is the amount of furniture
    that its centre feature columns see, Q(forward) a constant 0.5, so furniture ahead makes it turn."""
    net = NavQNetwork(3, channels=(4, 4, 4), subgoal_channels=2, hidden=8, image_size=32)
    with torch.no_grad():
        for p in net.parameters():
            p.zero_()
        net.trunk[0].weight[0, FURNITURE] = 1.0
        net.trunk[2].weight[0, 0] = 1.0
        net.trunk[4].weight[0, 0] = 1.0
        net.head[0].weight[0, 0, 1, 1] = 1.0
        for y in range(4):
            net.head[3].weight[0, [y * 4 + 1, y * 4 + 2]] = 1.0
        net.head[5].weight[1, 0] = 1.0
        net.head[5].bias[0] = 0.5
    return net.eval().requires_grad_(False)


def test_every_method_is_scored_on_the_decisive_states_of_a_dqn(compose_config):
    cfg = compose_config("explain", ["explain.step=64", "explain.bootstrap=50", "explain.smoothgrad_samples=2",
                                     "explain.ig_steps=4", "explain.perturbation_stride=4",
                                     "explain.ground_truth.states=16", "explain.ground_truth.max_per_episode=4",
                                     "explain.ground_truth.max_episodes=20", "explain.epsilon=0.2"])  # fmt: skip
    net = centre_furniture_network()
    truth, maps, result = ground_truth_of_run(net, AttentionBranch(net.feature_channels).eval(), ENV, cfg)
    assert result["counts"]["rows"] == len(truth) >= 8
    assert set(result["methods"]) == {*METHODS, "nearest_obstacle"}  # semantic input: the image prior joins
    assert all(m.shape == truth.masks.shape for m in maps.values())
    # the renderer's classes agree with the semantic image the DQN saw, and hold the item as furniture
    assert torch.equal(truth.classes.long(), truth.images.argmax(1)) and (truth.classes[truth.masks] == FURNITURE).all()
    assert sum(result["counts"]["class_pixels"].values()) == pytest.approx(1.0)
    assert result["counts"]["class_pixels"] == pytest.approx(class_mass(torch.ones(truth.masks.shape), truth.classes))
    scores = result["methods"]
    # a map of what this network reads puts more than its even share of mass on the item; random does not
    assert scores["perturbation"]["mass_ratio"]["low"] > 1.0 > scores["random"]["mass_ratio"]["low"]
    # deleting the item's own pixels into the render without it flips the decision: the perturbation map's
    # deletion falls faster than random's
    deletion = {m: scores[m]["deletion_to_counterfactual"]["mean"] for m in ("perturbation", "random")}
    assert deletion["perturbation"] < deletion["random"]
    assert set(result["target"]) == {"random", "edges", "nearest_obstacle", "visual_backprop", "grad_cam"}
