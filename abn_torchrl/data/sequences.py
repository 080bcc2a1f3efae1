"""Replayed sequences for a recurrent Q-network (DRQN / R2D2), or its one-frame control: consecutive transitions of
one worker stream."""

from __future__ import annotations

import torch
from tensordict import TensorDictBase

LOSS_MASK_KEY = "loss_mask"  # False on a sequence's warm-up steps: DQNLoss (loss_mask_key) leaves them out


def as_sequences(transitions: TensorDictBase, length: int, warmup: int) -> TensorDictBase:
    """``transitions`` (T,), consecutive (n-step) transitions of one worker stream, as (T // length, length)
    sequences; the last T % length are dropped (a stream's first batch, short by the n-step hold-back).

    Each sequence starts from the hidden state stored at collection (``recurrent_state``: R2D2's stored state)
    and resets where ``is_init`` is set. ``("next", "is_init")`` becomes ``is_init``, so that the target's pass over
    the next observations resets at the same steps: each of those then starts from ``("next",
    "recurrent_state")``, the hidden state its first next observation was read with. ``loss_mask`` is False on
    the first ``warmup`` steps of every sequence (R2D2's burn-in, here with the gradient kept).
    """
    n = transitions.shape[0] // length
    sequences = transitions[: n * length].reshape(n, length)
    if "is_init" in sequences:  # a recurrent actor's; a one-frame actor stores no state
        sequences.set(("next", "is_init"), sequences.get("is_init").clone())
    mask = torch.ones(n, length, dtype=torch.bool)
    mask[:, :warmup] = False
    sequences.set(LOSS_MASK_KEY, mask)
    return sequences
