"""ProportionalSampler: prioritized replay in a torchrl replay buffer, without torchrl's C++ sum tree."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

from abn_torchrl.data import ProportionalSampler


def _buffer(capacity: int = 4, alpha: float = 1.0, beta: float = 1.0) -> TensorDictReplayBuffer:
    sampler = ProportionalSampler(capacity, alpha, beta)
    buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(capacity), sampler=sampler, batch_size=8)
    buffer.extend(TensorDict({"x": torch.arange(capacity)}, batch_size=[capacity]))
    return buffer


def test_draws_follow_the_priorities_and_weights_correct_for_them():
    torch.manual_seed(0)
    buffer = _buffer()
    buffer.update_priority(torch.arange(4), torch.tensor([1.0, 2.0, 3.0, 4.0]))
    batch = buffer.sample(40000)
    share = torch.bincount(batch["x"], minlength=4).float() / 40000
    torch.testing.assert_close(share, torch.tensor([0.1, 0.2, 0.3, 0.4]), atol=0.01, rtol=0)
    weight = {int(x): float(w) for x, w in zip(batch["x"], batch["priority_weight"], strict=True)}
    assert weight == pytest.approx({0: 1.0, 1: 0.5, 2: 1 / 3, 3: 0.25}, rel=1e-4)  # (N P)^-1 over its maximum


def test_new_transitions_get_the_highest_priority_so_far_and_alpha_zero_is_uniform():
    buffer = _buffer(alpha=0.5)
    buffer.update_priority(torch.arange(4), torch.tensor([16.0, 1.0, 1.0, 1.0]))
    buffer.extend(TensorDict({"x": torch.tensor([9])}, batch_size=[1]))  # overwrites slot 0 (capacity 4)
    assert buffer.sampler.state_dict()["powered"][0] == pytest.approx(4.0, rel=1e-4)  # 16 ** 0.5
    uniform = _buffer(alpha=0.0)
    uniform.update_priority(torch.arange(4), torch.tensor([100.0, 1.0, 1.0, 1.0]))
    assert uniform.sample(16)["priority_weight"].eq(1).all()


def test_state_round_trips_and_bad_arguments_are_errors():
    buffer = _buffer()
    buffer.update_priority(torch.tensor([2]), torch.tensor([7.0]))
    other = ProportionalSampler(4, 1.0, 1.0)
    other.load_state_dict(buffer.sampler.state_dict())
    torch.testing.assert_close(other.state_dict()["powered"], buffer.sampler.state_dict()["powered"])
    assert other.default_priority == pytest.approx(7.0)
    for kwargs, key in (({"alpha": 1.5}, "alpha"), ({"beta": -0.1}, "beta"), ({"max_capacity": 0}, "max_capacity")):
        with pytest.raises(ValueError, match=key):
            ProportionalSampler(**({"max_capacity": 4, "alpha": 0.5, "beta": 0.5} | kwargs))
    with pytest.raises(RuntimeError, match="empty"):
        ProportionalSampler(4, 0.5, 0.5).sample(LazyTensorStorage(4), 2)
