"""NavQNetwork: shapes, the sub-goal injection, the exposed parts, the torchrl actor and its recurrent variant."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict
from torchrl.modules import set_recurrent_mode

from abn_torchrl.envs import make_env
from abn_torchrl.modules import NavQNetwork, SubgoalMaps, carry_recurrent_state, make_q_actor


@pytest.fixture
def net() -> NavQNetwork:
    torch.manual_seed(0)
    return NavQNetwork(in_channels=3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32)


def test_output_shape_for_single_and_batched_inputs(net):
    assert net(torch.rand(3, 32, 32), torch.rand(2)).shape == (3,)
    assert net(torch.rand(5, 3, 32, 32), torch.rand(5, 2)).shape == (5, 3)
    assert net(torch.rand(2, 4, 3, 32, 32), torch.rand(2, 4, 2)).shape == (2, 4, 3)


def test_features_are_conv_maps_plus_constant_subgoal_maps(net):
    features = net.features(torch.rand(5, 3, 32, 32), torch.rand(5, 2))
    assert features.shape == (5, 16 + 4, 4, 4) and net.feature_size == (4, 4)
    maps = features[:, 16:]
    assert ((maps > 0) & (maps < 1)).all()  # sigmoid range
    assert torch.allclose(maps, maps[..., :1, :1].expand_as(maps))  # a scalar per map, broadcast


def test_head_on_features_equals_forward(net):
    image, subgoal = torch.rand(4, 3, 32, 32), torch.rand(4, 2)
    torch.testing.assert_close(net.q_values(net.features(image, subgoal)), net(image, subgoal))


def test_changing_only_the_subgoal_changes_the_q_values(net):
    image = torch.rand(1, 3, 32, 32)
    left, right = net(image, torch.tensor([[0.5, 0.5]])), net(image, torch.tensor([[-0.5, 0.5]]))
    assert not torch.allclose(left, right)
    conv_left = net.features(image, torch.tensor([[0.5, 0.5]]))[:, :16]
    conv_right = net.features(image, torch.tensor([[-0.5, 0.5]]))[:, :16]
    torch.testing.assert_close(conv_left, conv_right)  # the image path does not see the sub-goal


def test_subgoal_maps_match_a_1x1_convolution_by_hand():
    maps = SubgoalMaps(2, 3)
    scalars = torch.tensor([[0.3, -0.7]])
    out = maps(scalars, (2, 5))
    expected = torch.sigmoid(scalars @ maps.conv.weight[:, :, 0, 0].T + maps.conv.bias)
    assert out.shape == (1, 3, 2, 5)
    torch.testing.assert_close(out[0, :, 1, 4], expected[0])


def test_actor_writes_greedy_action_and_action_values(net):
    actor = make_q_actor(net)
    td = actor(TensorDict({"image": torch.rand(6, 3, 32, 32), "subgoal_features": torch.rand(6, 2)}, [6]))
    assert td["action_value"].shape == (6, 3)
    assert torch.equal(td["action"], td["action_value"].argmax(-1))
    assert td["action"].dtype == torch.int64


def test_the_dueling_head_is_value_plus_centred_advantage():
    torch.manual_seed(0)
    net = NavQNetwork(in_channels=3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32, dueling=True)
    features = net.features(torch.rand(5, 3, 32, 32), torch.rand(5, 2))
    hidden = net.head[:-1](features)
    dueling = net.head[-1]
    advantage = dueling.advantage(hidden)
    torch.testing.assert_close(net.q_values(features), dueling.value(hidden) + advantage - advantage.mean(-1, True))
    torch.testing.assert_close(net.q_values(features).mean(-1, keepdim=True), dueling.value(hidden))


@pytest.fixture(params=[False, True], ids=["gru_alone", "skip"])
def recurrent(request) -> NavQNetwork:
    torch.manual_seed(0)
    return NavQNetwork(in_channels=3, channels=(8, 16, 16), subgoal_channels=4, hidden=32, image_size=32,
                       recurrent_hidden=12, recurrent_skip=request.param)  # fmt: skip


def test_a_recurrent_actor_on_a_sequence_equals_its_steps_one_at_a_time(recurrent):
    # the sequence holds two episodes (is_init at 0 and 3) and starts again mid-episode from its stored state
    actor, steps = make_q_actor(recurrent), 6
    image, subgoal = torch.rand(steps, 3, 32, 32), torch.rand(steps, 2)
    is_init = torch.tensor([True, False, False, True, False, False])[:, None]
    hidden, stepwise, stored = torch.zeros(1, 1, 12), [], []
    for t in range(steps):
        hidden = hidden * ~is_init[t]  # the primer's zeros at a reset
        td = actor(TensorDict({"image": image[t : t + 1], "subgoal_features": subgoal[t : t + 1],
                               "is_init": is_init[t : t + 1], "recurrent_state": hidden}, [1]))  # fmt: skip
        stepwise.append(td["action_value"])
        stored.append(hidden)
        hidden = td["next", "recurrent_state"]
    stepwise, stored = torch.cat(stepwise), torch.cat(stored)
    assert not torch.allclose(stepwise[1], stepwise[4])  # the hidden state changes the Q-values
    for start in (0, 1, 4):
        sequence = TensorDict({"image": image[start:], "subgoal_features": subgoal[start:], "is_init": is_init[start:],
                               "recurrent_state": stored[start:]}, [steps - start]).unsqueeze(0)  # fmt: skip
        with set_recurrent_mode(True):
            actor(sequence)
        torch.testing.assert_close(sequence["action_value"][0], stepwise[start:])


def test_the_skip_gives_the_last_layer_the_gru_input_beside_its_output(recurrent):
    td = TensorDict({"image": torch.rand(4, 3, 32, 32), "subgoal_features": torch.rand(4, 2),
                     "is_init": torch.ones(4, 1, dtype=torch.bool)}, [4])  # fmt: skip
    make_q_actor(recurrent)(td)
    last = recurrent.out.last if recurrent.recurrent_skip else recurrent.out
    read = torch.cat([td["embed"], td["embed_out"]], -1) if recurrent.recurrent_skip else td["embed_out"]
    assert last.in_features == (32 + 12 if recurrent.recurrent_skip else 12)
    torch.testing.assert_close(td["action_value"], last(read))


def test_a_recurrent_network_has_no_q_values_without_its_hidden_state(recurrent):
    features = recurrent.features(torch.rand(2, 3, 32, 32), torch.rand(2, 2))
    with pytest.raises(TypeError, match="hidden state"):
        recurrent.q_values(features)


def test_the_env_carries_a_recurrent_actors_hidden_state_and_resets_it(recurrent):
    env = make_env({"layout": ["living_room"], "image_size": 32, "max_steps": 12, "clutter": {"max_count": 0}})
    assert carry_recurrent_state(env, make_q_actor(NavQNetwork(3, image_size=32))) is env  # one-frame: unchanged
    actor = make_q_actor(recurrent)
    env = carry_recurrent_state(env, actor)
    env.set_seed(0)
    with torch.no_grad():
        first, second = env.rollout(4, actor), env.rollout(4, actor)
    for rollout in (first, second):
        assert rollout["is_init"].squeeze(-1).tolist() == [True, False, False, False]
        assert not rollout["recurrent_state"][0].any() and rollout["recurrent_state"][1:].abs().sum(-1).gt(0).all()
        torch.testing.assert_close(rollout["recurrent_state"][1:], rollout["next", "recurrent_state"][:-1])
