"""ProportionalSampler: prioritized experience replay over a flat priority tensor."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
from torchrl.data.replay_buffers.samplers import Sampler
from torchrl.data.replay_buffers.storages import Storage


class ProportionalSampler(Sampler):
    """Prioritized experience replay, proportional variant (Schaul et al., 2016): transition ``i`` is
    drawn with probability ``P(i) = p_i^alpha / sum_k p_k^alpha`` and weighted by
    ``(N P(i))^-beta / max_k (N P(k))^-beta`` under ``"priority_weight"``, the key ``DQNLoss`` weights its
    loss by. New transitions get the highest priority seen so far, so each is replayed soon.

    torchrl's ``PrioritizedSampler`` keeps its priorities in a C++ sum tree, and the extension of the
    installed torchrl build does not load against torch 2.13 ("SumSegmentTreeFp32 is not available").
    A multinomial draw over the whole priority tensor does the same job: drawing 64 of 50 000 transitions
    and writing their priorities back takes 0.25 ms, against ~50 ms for the DQN update that uses them.

    Give the buffer's priorities with ``ReplayBuffer.update_priority(index, priority)``; the priority is
    what the loss writes (``DQNLoss``: the squared TD error, so ``alpha=0.5`` draws in proportion to |TD|).

    Args:
        max_capacity: the storage's capacity.
        alpha: priority exponent (0: uniform).
        beta: importance-sampling exponent (1: full correction of the sampling bias).
        eps: added to every priority, so that every transition can still be drawn.
    """

    def __init__(self, max_capacity: int, alpha: float, beta: float, eps: float = 1e-6) -> None:
        if not (isinstance(max_capacity, int) and max_capacity > 0):
            raise ValueError(f"max_capacity must be a positive integer, got {max_capacity!r}")
        for name, value in (("alpha", alpha), ("beta", beta)):
            if not 0 <= value <= 1:
                raise ValueError(f"{name} must be in [0, 1], got {value!r}")
        self.alpha, self.beta, self.eps = float(alpha), float(beta), float(eps)
        self._powered = torch.zeros(max_capacity, dtype=torch.float64)  # p_i^alpha
        self._max_priority = 1.0

    def sample(self, storage: Storage, batch_size: int) -> tuple[torch.Tensor, dict]:
        size = len(storage)
        if size == 0:
            raise RuntimeError("cannot sample from an empty replay buffer")
        powered = self._powered[:size]
        index = torch.multinomial(powered, batch_size, replacement=True, generator=self._rng)
        probability = powered / powered.sum()
        weight = (probability[index] / probability.min()).pow(-self.beta)  # (N P(i))^-beta over its maximum
        return index, {"priority_weight": weight.to(torch.float32)}

    def add(self, index: int | torch.Tensor) -> None:
        self.extend(torch.as_tensor(index).reshape(-1))

    def extend(self, index: torch.Tensor) -> None:
        self._powered[torch.as_tensor(index).reshape(-1)] = self._max_priority**self.alpha

    def update_priority(
        self, index: int | torch.Tensor, priority: float | torch.Tensor, *, storage: Storage | None = None
    ) -> None:
        priority = torch.as_tensor(priority, dtype=torch.float64).detach().reshape(-1) + self.eps
        self._powered[torch.as_tensor(index).reshape(-1)] = priority.pow(self.alpha)
        self._max_priority = max(self._max_priority, float(priority.max()))

    @property
    def default_priority(self) -> float:
        return self._max_priority

    def state_dict(self) -> dict[str, Any]:
        return {"powered": self._powered.clone(), "max_priority": self._max_priority}

    def load_state_dict(self, state_dict: dict[str, Any]) -> None:
        self._powered.copy_(state_dict["powered"])
        self._max_priority = float(state_dict["max_priority"])

    def _empty(self) -> None:
        self._powered.zero_()
        self._max_priority = 1.0

    def dumps(self, path: str | Path) -> None:
        Path(path).mkdir(parents=True, exist_ok=True)  # ReplayBuffer.dumps gives a folder that does not exist yet
        torch.save(self.state_dict(), Path(path) / "sampler.pt")

    def loads(self, path: str | Path) -> None:
        self.load_state_dict(torch.load(Path(path) / "sampler.pt"))

    def __repr__(self) -> str:
        return f"{type(self).__name__}(capacity={len(self._powered)}, alpha={self.alpha}, beta={self.beta})"
