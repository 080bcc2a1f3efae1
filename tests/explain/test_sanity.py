"""The model-randomisation sanity check's parts."""

from __future__ import annotations

import torch

from abn_torchrl.explain.sanity import reinitialised, spearman_per_map, with_random_trunk
from abn_torchrl.modules import AttentionBranch, NavQNetwork


def test_reinitialised_copies_are_new_and_reproducible_and_leave_the_original():
    branch = AttentionBranch(24, hidden=(8,))
    before = [p.clone() for p in branch.parameters()]
    a, b = reinitialised(branch, seed=1), reinitialised(branch, seed=1)
    assert all(torch.equal(p, q) for p, q in zip(before, branch.parameters(), strict=True))
    assert all(torch.equal(p, q) for p, q in zip(a.parameters(), b.parameters(), strict=True))
    assert not torch.equal(next(a.parameters()), before[0])


def test_random_trunk_keeps_the_head():
    dqn = NavQNetwork(3, channels=(8, 16, 16), hidden=32, image_size=32)
    clone = with_random_trunk(dqn, seed=0)
    assert not torch.equal(clone.trunk[0].weight, dqn.trunk[0].weight)
    assert torch.equal(clone.head[0].weight, dqn.head[0].weight)


def test_spearman_of_same_reversed_and_constant_maps():
    maps = torch.rand(3, 8, 8)
    assert torch.allclose(torch.from_numpy(spearman_per_map(maps, maps * 2 + 1)), torch.ones(3, dtype=torch.float64))
    assert torch.allclose(torch.from_numpy(spearman_per_map(maps, -maps)), -torch.ones(3, dtype=torch.float64))
    assert (spearman_per_map(maps, torch.zeros(3, 8, 8)) == 0).all()
