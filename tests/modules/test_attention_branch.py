"""The attention branch and the explained policy: shapes, map range, and exactly the DQN's actions."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict
from torchrl.collectors import Collector

from abn_torchrl.envs import make_env
from abn_torchrl.modules import (
    AttentionBranch,
    ExplainedQNetwork,
    NavQNetwork,
    SharedConvExplainedQNetwork,
    attention_map,
    make_explained_policy,
)

ENV = {"input": "semantic", "layout": ["living_room"], "image_size": 32, "max_steps": 30}


@pytest.fixture
def parts():
    torch.manual_seed(0)
    dqn = NavQNetwork(3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32).eval()
    return dqn, AttentionBranch(dqn.feature_channels, hidden=(16,)).eval()


def test_branch_outputs_logits_and_non_negative_action_maps(parts):
    dqn, branch = parts
    features = dqn.features(torch.rand(5, 3, 32, 32), torch.rand(5, 2))
    logits, maps = branch(features)
    assert logits.shape == (5, 3) and maps.shape == (5, 3, 4, 4)
    assert (maps >= 0).all()
    torch.testing.assert_close(logits, maps.mean(dim=(-2, -1)))  # global average pooling


def test_map_variants(parts):
    _, branch = parts
    maps = torch.rand(4, 3, 2, 2)
    torch.testing.assert_close(attention_map(maps, "mean"), maps.mean(1))
    action = torch.tensor([0, 2, 1, 2])
    torch.testing.assert_close(attention_map(maps, "action", action), maps[torch.arange(4), action])
    with pytest.raises(ValueError, match="map variant"):
        attention_map(maps, "max")


def test_explained_policy_gives_the_dqns_actions_and_input_sized_maps(parts):
    dqn, branch = parts
    policy = make_explained_policy(dqn, branch)
    image, subgoal = torch.rand(256, 3, 32, 32), torch.rand(256, 2) * 2 - 1
    out = policy(TensorDict({"image": image, "subgoal_features": subgoal}, [256]))
    with torch.no_grad():
        q_values = dqn(image, subgoal)
    assert torch.equal(out["action"], q_values.argmax(-1))
    torch.testing.assert_close(out["action_value"], q_values)
    assert out["attention_map"].shape == (256, 32, 32) and out["attention_map_raw"].shape == (256, 4, 4)
    assert (out["attention_map"] >= 0).all()
    torch.testing.assert_close(out["attention_probs"].sum(-1), torch.ones(256))


def test_the_explained_policy_gives_the_maps_of_the_unfused_branch(parts):
    dqn, branch = parts
    with torch.no_grad():  # batch-norm statistics that are not the identity, so folding them matters
        for layer in branch.layers:
            if isinstance(layer, torch.nn.BatchNorm2d):
                layer.running_mean.uniform_(-0.5, 0.5)
                layer.running_var.uniform_(0.5, 2.0)
    image, subgoal = torch.rand(64, 3, 32, 32), torch.rand(64, 2) * 2 - 1
    out = make_explained_policy(dqn, branch)(TensorDict({"image": image, "subgoal_features": subgoal}, [64]))
    with torch.no_grad():
        expected = ExplainedQNetwork(dqn, branch.eval())(image, subgoal)
        reference = torch.nn.functional.interpolate(expected[5][:, None], size=(32, 32), mode="bilinear")[:, 0]
    torch.testing.assert_close(out["attention_logits"], expected[3])
    torch.testing.assert_close(out["attention_map"], expected[6])
    torch.testing.assert_close(expected[6], reference)  # the matrix upsampling is F.interpolate's bilinear
    assert sum(isinstance(m, torch.nn.BatchNorm2d) for m in branch.fused().modules()) == 0
    assert sum(isinstance(m, torch.nn.BatchNorm2d) for m in branch.modules()) == 2  # the original is untouched


@pytest.mark.parametrize("batch", [1, 64])
def test_the_policy_stacks_the_heads_first_convolutions_and_gives_the_same_outputs(parts, batch):
    dqn, branch = parts
    policy = make_explained_policy(dqn, branch, variant="action")
    assert isinstance(policy.module, SharedConvExplainedQNetwork)
    assert policy.module.first_conv.out_channels == dqn.head[0].out_channels + branch.layers[0].out_channels
    image, subgoal = torch.rand(batch, 3, 32, 32), torch.rand(batch, 2) * 2 - 1
    out = policy(TensorDict({"image": image, "subgoal_features": subgoal}, [batch]))
    with torch.no_grad():
        expected = ExplainedQNetwork(dqn, branch.fused(), "action")(image, subgoal)
    assert torch.equal(out["action"], expected[1])
    for key, index in {"action_value": 0, "chosen_action_value": 2, "attention_logits": 3, "attention_map": 6}.items():
        torch.testing.assert_close(out[key], expected[index])


def test_a_branch_without_the_heads_first_convolution_keeps_its_own(parts):
    dqn, _ = parts
    branch = AttentionBranch(dqn.feature_channels, hidden=()).eval()  # a 1x1 convolution first: not the head's 3x3
    policy = make_explained_policy(dqn, branch)
    assert type(policy.module) is ExplainedQNetwork
    image, subgoal = torch.rand(8, 3, 32, 32), torch.rand(8, 2)
    with torch.no_grad():
        assert torch.equal(policy(TensorDict({"image": image, "subgoal_features": subgoal}, [8]))["action"],
                           dqn(image, subgoal).argmax(-1))  # fmt: skip
    with pytest.raises(ValueError, match="same convolution"):
        SharedConvExplainedQNetwork(dqn, branch.fused())


def test_explained_policy_runs_in_rollouts_and_collectors(parts):
    dqn, branch = parts
    policy = make_explained_policy(dqn, branch, variant="action")
    env = make_env(ENV, seed=0)
    rollout = env.rollout(12, policy, break_when_any_done=False)
    with torch.no_grad():
        assert torch.equal(rollout["action"], dqn(rollout["image"], rollout["subgoal_features"]).argmax(-1))
    assert rollout["attention_map"].shape == (12, 32, 32)
    collector = Collector(lambda: make_env(ENV, seed=1), policy, frames_per_batch=16, total_frames=16,
                          auto_register_policy_transforms=False)  # fmt: skip
    batch = next(iter(collector))
    collector.shutdown()
    assert batch["attention_map"].shape == (16, 32, 32)


def test_explaining_leaves_the_dqns_requires_grad_as_it_was(parts):
    dqn, branch = parts
    dqn.head.requires_grad_(False)  # a mix, so that neither a freeze nor an unfreeze would pass
    before = [p.requires_grad for p in dqn.parameters()]
    assert any(before) and not all(before)
    ExplainedQNetwork(dqn, branch)
    make_explained_policy(dqn, branch, variant="action")
    assert [p.requires_grad for p in dqn.parameters()] == before


def test_unknown_map_variant_is_rejected(parts):
    with pytest.raises(ValueError, match="map variant"):
        make_explained_policy(*parts, variant="max")
