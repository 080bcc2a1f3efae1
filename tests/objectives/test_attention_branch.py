"""AttentionBranchLoss: keys and set_keys, Q-values from the tensordict or the frozen DQN, the
frozen-DQN invariant, and learning the DQN's decisions."""

from __future__ import annotations

import copy

import torch
from tensordict import TensorDict

from abn_torchrl.modules import AttentionBranch, NavQNetwork
from abn_torchrl.objectives import AttentionBranchLoss


def make_parts(seed: int = 0):
    torch.manual_seed(seed)
    dqn = NavQNetwork(3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32)
    return dqn, AttentionBranch(dqn.feature_channels, hidden=(16, 16))


def batch(n: int, seed: int = 1) -> TensorDict:
    generator = torch.Generator().manual_seed(seed)
    return TensorDict({"image": torch.rand(n, 3, 32, 32, generator=generator),
                       "subgoal_features": torch.rand(n, 2, generator=generator) * 2 - 1}, [n])  # fmt: skip


def test_output_keys_and_detached_diagnostics():
    loss = AttentionBranchLoss(*reversed(make_parts()))
    out = loss(batch(16))
    assert set(out.keys()) == {"loss_attention", "agreement", "entropy"}
    assert out["loss_attention"].requires_grad
    assert not out["agreement"].requires_grad and not out["entropy"].requires_grad
    assert 0 <= out["agreement"] <= 1 and 0 <= out["entropy"] <= torch.log(torch.tensor(3.0)) + 1e-5


def test_q_values_are_read_from_the_configured_key():
    dqn, branch = make_parts()
    loss = AttentionBranchLoss(branch, dqn)
    data = batch(64)
    features = dqn.features(data["image"], data["subgoal_features"]).detach()
    logits, _ = branch(features)
    label = logits.argmax(-1)  # Q-values whose argmax is the branch's own choice -> agreement 1
    loss.set_keys(action_value="teacher_q")
    assert "teacher_q" in loss.in_keys and "action_value" not in loss.in_keys
    data["teacher_q"] = torch.nn.functional.one_hot(label, 3).float()
    assert loss(data)["agreement"] == 1.0
    data["action_value"] = torch.nn.functional.one_hot((label + 1) % 3, 3).float()  # ignored: other key
    assert loss(data)["agreement"] == 1.0


def test_missing_q_values_are_computed_by_the_frozen_dqn():
    dqn, branch = make_parts()
    loss = AttentionBranchLoss(branch, dqn)
    data = batch(32)
    with_q = data.clone()
    with torch.no_grad():
        with_q["action_value"] = dqn(data["image"], data["subgoal_features"])
    torch.testing.assert_close(loss(data)["loss_attention"], loss(with_q)["loss_attention"])


def test_the_dqn_is_frozen_and_not_a_parameter_of_the_loss():
    dqn, branch = make_parts()
    before = copy.deepcopy(dqn.state_dict())
    loss = AttentionBranchLoss(branch, dqn)
    dqn_params = {id(p) for p in dqn.parameters()}
    assert not dqn_params & {id(p) for p in loss.parameters()}
    assert not any(key.startswith("dqn") for key in loss.state_dict())
    optimizer = torch.optim.SGD(loss.parameters(), lr=0.1, momentum=0.9)
    for step in range(20):
        out = loss(batch(32, seed=step))
        optimizer.zero_grad()
        out["loss_attention"].backward()
        optimizer.step()
    after = dqn.state_dict()
    assert all(torch.equal(before[key], after[key]) for key in before)


def test_training_raises_agreement_well_above_chance():
    dqn, branch = make_parts(seed=3)
    teach = torch.optim.Adam(dqn.parameters(), lr=3e-3)
    for step in range(150):  # a teacher that turns toward the sub-goal and goes forward when it is ahead
        data = batch(64, seed=100 + step)
        angle = data["subgoal_features"][:, 0]
        target = torch.where(angle > 0.2, 1, torch.where(angle < -0.2, 2, 0))
        teach.zero_grad()
        torch.nn.functional.cross_entropy(dqn(data["image"], data["subgoal_features"]), target).backward()
        teach.step()
    loss = AttentionBranchLoss(branch, dqn)
    train, val = batch(1024, seed=10), batch(256, seed=11)
    with torch.no_grad():
        val_label = dqn(val["image"], val["subgoal_features"]).argmax(-1)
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
