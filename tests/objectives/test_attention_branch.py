"""AttentionBranchLoss: keys and set_keys, only the branch's parameters, and learning the DQN's decisions."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict

from abn_torchrl.modules import AttentionBranch, NavQNetwork
from abn_torchrl.objectives import AttentionBranchLoss


def make_parts(seed: int = 0):
    torch.manual_seed(seed)
    dqn = NavQNetwork(3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32)
    return dqn, AttentionBranch(dqn.feature_channels, hidden=(16, 16))


def states(n: int, seed: int) -> tuple[torch.Tensor, torch.Tensor]:
    generator = torch.Generator().manual_seed(seed)
    return torch.rand(n, 3, 32, 32, generator=generator), torch.rand(n, 2, generator=generator) * 2 - 1


def batch(dqn: NavQNetwork, n: int, seed: int = 1) -> TensorDict:
    """States with the frozen DQN's feature maps and Q-values, as the distillation dataset stores them."""
    image, subgoal = states(n, seed)
    with torch.no_grad():
        features = dqn.features(image, subgoal)
        q_values = dqn.q_values(features)
    return TensorDict({"dqn_features": features, "action_value": q_values}, [n])


def test_output_keys_and_detached_diagnostics():
    dqn, branch = make_parts()
    loss = AttentionBranchLoss(branch)
    assert loss.in_keys == ["dqn_features", "action_value"]
    out = loss(batch(dqn, 16))
    assert set(out.keys()) == {"loss_attention", "agreement", "entropy"}
    assert out["loss_attention"].requires_grad
    assert not out["agreement"].requires_grad and not out["entropy"].requires_grad
    assert 0 <= out["agreement"] <= 1 and 0 <= out["entropy"] <= torch.log(torch.tensor(3.0)) + 1e-5


def test_keys_are_read_from_the_configured_names():
    dqn, branch = make_parts()
    loss = AttentionBranchLoss(branch)
    data = batch(dqn, 64)
    label = branch(data["dqn_features"])[0].argmax(-1)  # Q-values whose argmax is the branch's choice -> agreement 1
    loss.set_keys(action_value="teacher_q", features="stored_features")
    assert loss.in_keys == ["stored_features", "teacher_q"]
    data["teacher_q"] = torch.nn.functional.one_hot(label, 3).float()
    data["stored_features"] = data.pop("dqn_features")
    assert loss(data)["agreement"] == 1.0
    data["action_value"] = torch.nn.functional.one_hot((label + 1) % 3, 3).float()  # ignored: other key
    assert loss(data)["agreement"] == 1.0


def test_missing_q_values_or_features_are_an_error():
    dqn, branch = make_parts()
    loss = AttentionBranchLoss(branch)
    for key in ("action_value", "dqn_features"):
        with pytest.raises(KeyError, match=key):
            loss(batch(dqn, 4).exclude(key))


def test_only_the_branch_is_a_parameter_of_the_loss():
    dqn, branch = make_parts()
    loss = AttentionBranchLoss(branch)
    assert [id(p) for p in loss.parameters()] == [id(p) for p in branch.parameters()]
    assert set(loss.state_dict()) == {f"branch.{key}" for key in branch.state_dict()}


def test_training_raises_agreement_well_above_chance():
    dqn, branch = make_parts(seed=3)
    teach = torch.optim.Adam(dqn.parameters(), lr=3e-3)
    for step in range(150):  # a teacher that turns toward the sub-goal and goes forward when it is ahead
        image, subgoal = states(64, seed=100 + step)
        target = torch.where(subgoal[:, 0] > 0.2, 1, torch.where(subgoal[:, 0] < -0.2, 2, 0))
        teach.zero_grad()
        torch.nn.functional.cross_entropy(dqn(image, subgoal), target).backward()
        teach.step()
    loss = AttentionBranchLoss(branch)
    train, val = batch(dqn, 1024, seed=10), batch(dqn, 256, seed=11)
    val_label = val["action_value"].argmax(-1)
    chance = torch.bincount(val_label, minlength=3).max().item() / len(val_label)
    assert chance < 0.8  # the teacher's decisions are not trivial
    optimizer = torch.optim.SGD(loss.parameters(), lr=0.1, momentum=0.9)
    for _ in range(15):
        for chunk in train.split(64):
            out = loss(chunk)
            optimizer.zero_grad()
            out["loss_attention"].backward()
            optimizer.step()
    branch.eval()
    assert loss(val)["agreement"].item() >= min(0.95, chance + 0.15)


def test_temperature_labels_are_the_softened_q_values():
    dqn, branch = make_parts()
    data = batch(dqn, 32)
    logits = branch(data["dqn_features"])[0].detach()
    paper = AttentionBranchLoss(branch)(data)["loss_attention"].item()
    # a temperature far below the Q-value gaps: softmax(Q / T) is the one-hot argmax, and the KL is the cross-entropy
    cold = AttentionBranchLoss(branch, temperature=1e-6)(data)["loss_attention"].item()
    assert cold == pytest.approx(paper, rel=1e-4)
    target = (data["action_value"] / 2.0).softmax(-1)
    kl = (target * (target.log() - logits.log_softmax(-1))).sum(-1).mean().item()
    soft = AttentionBranchLoss(branch, temperature=2.0)(data)
    assert soft["loss_attention"].item() == pytest.approx(kl, rel=1e-4) and abs(kl - paper) > 1e-3
    assert soft["agreement"] == AttentionBranchLoss(branch)(data)["agreement"]  # agreement stays top-1 with the argmax


def test_negative_temperature_is_an_error():
    with pytest.raises(ValueError, match="temperature must be non-negative"):
        AttentionBranchLoss(make_parts()[1], temperature=-0.1)
