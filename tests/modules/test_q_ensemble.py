"""QEnsemble: the mean of its members' Q-values, acted on greedily through the torchrl actor; bad members refused."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict

from abn_torchrl.modules import NavQNetwork, QEnsemble, make_q_actor


def network(seed: int, recurrent_hidden: int = 0) -> NavQNetwork:
    torch.manual_seed(seed)
    return NavQNetwork(in_channels=3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32,
                       recurrent_hidden=recurrent_hidden)  # fmt: skip


def test_the_ensemble_acts_on_the_mean_of_its_members_q_values():
    members = [network(seed) for seed in range(3)]
    images, subgoals = torch.rand(64, 3, 32, 32), torch.rand(64, 2)
    each = torch.stack([member(images, subgoals) for member in members])
    td = make_q_actor(QEnsemble(members))(TensorDict({"image": images, "subgoal_features": subgoals}, [64]))
    torch.testing.assert_close(td["action_value"], each.mean(0))
    assert torch.equal(td["action"], each.mean(0).argmax(-1))


def test_the_ensemble_can_choose_an_action_that_no_member_prefers():
    members = [network(0), network(1)]
    for member, bias in zip(members, ([1.0, 0.0, 0.9], [0.0, 1.0, 0.9]), strict=True):
        with torch.no_grad():
            member.head[-1].weight.zero_()
            member.head[-1].bias.copy_(torch.tensor(bias))  # Q-values: these, whatever the input
    td = TensorDict({"image": torch.rand(4, 3, 32, 32), "subgoal_features": torch.rand(4, 2)}, [4])
    assert [make_q_actor(m)(td.clone())["action"].unique().tolist() for m in members] == [[0], [1]]
    assert make_q_actor(QEnsemble(members))(td)["action"].tolist() == [2, 2, 2, 2]  # mean (0.5, 0.5, 0.9)


def test_one_member_and_a_recurrent_member_are_refused():
    with pytest.raises(ValueError, match="at least two Q-networks, got 1"):
        QEnsemble([network(0)])
    with pytest.raises(ValueError, match="one-frame Q-networks"):
        QEnsemble([network(0), network(1, recurrent_hidden=16)])
