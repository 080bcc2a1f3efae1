"""as_sequences: one worker's consecutive transitions cut into the sequences a recurrent network replays."""

from __future__ import annotations

import torch
from tensordict import TensorDict

from abn_torchrl.data import LOSS_MASK_KEY, as_sequences


def test_transitions_become_whole_sequences_with_the_next_resets_and_the_warmup_masked():
    steps = 11
    is_init = torch.zeros(steps, 1, dtype=torch.bool)
    is_init[[0, 6]] = True
    transitions = TensorDict({"step": torch.arange(steps), "is_init": is_init,
                              "next": {"is_init": torch.zeros(steps, 1, dtype=torch.bool)}}, [steps])  # fmt: skip
    sequences = as_sequences(transitions, length=4, warmup=1)
    assert sequences.shape == (2, 4)  # 8 of 11: the last 3 do not fill a sequence
    assert sequences["step"].tolist() == [[0, 1, 2, 3], [4, 5, 6, 7]]
    assert torch.equal(sequences["next", "is_init"], is_init[:8].reshape(2, 4, 1))
    assert sequences[LOSS_MASK_KEY].tolist() == [[False, True, True, True]] * 2
    assert not transitions["next", "is_init"].any()  # the caller's transitions keep their own
