"""LargeMarginLoss: DQfD's J_E on known Q-values, and training a real Q-network to the demonstrated actions."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule

from abn_torchrl.modules import NavQNetwork, make_q_actor
from abn_torchrl.objectives import LargeMarginLoss


def fixed_values() -> TensorDictModule:
    """A value network whose Q-values are the tensordict's ``q`` (the loss's arithmetic on known numbers)."""
    return TensorDictModule(torch.nn.Identity(), in_keys=["q"], out_keys=["action_value"])


def test_the_loss_is_the_margin_violation_of_the_demonstrated_action():
    q = torch.tensor([[2.0, 1.0, 0.0], [1.0, 0.5, 0.9], [0.0, 3.0, 1.0]])
    data = TensorDict({"q": q, "action": torch.tensor([0, 0, 0])}, [3])
    out = LargeMarginLoss(fixed_values(), margin=0.8)(data)
    # ahead by 1.0 > 0.8: 0; ahead by 0.1: 0.8 - 0.1; behind by 3.0: 3.0 + 0.8
    assert out["loss_margin"].item() == pytest.approx((0.0 + 0.7 + 3.8) / 3)
    assert out["demo_agreement"].item() == pytest.approx(2 / 3)
    assert data["action"].tolist() == [0, 0, 0]  # the demonstrated actions are read, not overwritten


def test_a_q_network_learns_the_demonstrated_actions_by_the_margin():
    torch.manual_seed(0)
    actor = make_q_actor(NavQNetwork(3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32))
    image, subgoal = torch.rand(32, 3, 32, 32), torch.rand(32, 2) * 2 - 1
    demonstrated = (subgoal[:, 0] > 0).long() * 2  # an action that depends on the sub-goal angle: 0 or 2
    data = TensorDict({"image": image, "subgoal_features": subgoal, "action": demonstrated}, [32])
    loss = LargeMarginLoss(actor, margin=0.8)
    assert loss.in_keys == ["image", "subgoal_features", "action"]
    optimizer = torch.optim.Adam(actor.parameters(), lr=3e-3)
    first = loss(data)
    for _ in range(150):
        out = loss(data)
        optimizer.zero_grad()
        out["loss_margin"].backward()
        optimizer.step()
    assert first["demo_agreement"] < 0.8 and loss(data)["demo_agreement"] == 1.0
    assert loss(data)["loss_margin"].item() < 0.05 * first["loss_margin"].item()
    with torch.no_grad():
        q = actor(data.select("image", "subgoal_features").clone())["action_value"]
    others = q.scatter(-1, demonstrated[:, None], -torch.inf).max(-1).values
    assert (q.gather(-1, demonstrated[:, None]).squeeze(-1) - others).min() > 0.7  # the margin, within a little


def test_a_margin_that_is_not_positive_is_refused():
    with pytest.raises(ValueError, match="margin must be positive"):
        LargeMarginLoss(fixed_values(), margin=0.0)
