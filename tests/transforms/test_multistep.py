"""WorkerMultiStep: n-step transitions from interleaved worker batches equal a brute-force n-step
computation on each worker's own stream, with the terminal flag of the window's last step."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict

from abn_torchrl.transforms.multistep import WorkerMultiStep, split_streams

N, GAMMA = 3, 0.9


def _stream(worker: int, length: int, ends: dict[int, bool], first_traj: int) -> TensorDict:
    """One worker's frames; ``ends`` maps a frame to True (terminated) or False (truncated)."""
    done = torch.zeros(length, 1, dtype=torch.bool)
    terminated = torch.zeros(length, 1, dtype=torch.bool)
    traj, current = [], first_traj
    for t in range(length):
        traj.append(current)
        if t in ends:
            done[t], terminated[t] = True, ends[t]
            current += 10  # ids stay unique across workers (first_traj differs by worker)
    obs = torch.arange(length, dtype=torch.float32)[:, None] + 1000 * worker
    return TensorDict({
        "obs": obs, "collector": {"traj_ids": torch.tensor(traj)},
        "next": {"obs": obs + 1, "reward": torch.rand(length, 1), "done": done, "terminated": terminated,
                 "truncated": done & ~terminated},
    }, [length])  # fmt: skip


def _brute_force(stream: TensorDict) -> dict[float, tuple[float, float, bool, int]]:
    """obs -> (n-step reward, next obs, terminated, steps) for every frame with a full window or a done."""
    out, length = {}, stream.shape[0]
    for t in range(length):
        reward = 0.0
        for k in range(N):
            if t + k >= length:
                break
            reward += GAMMA**k * float(stream["next", "reward"][t + k])
            if stream["next", "done"][t + k] or k == N - 1:
                out[float(stream["obs"][t])] = (reward, float(stream["next", "obs"][t + k]),
                                                bool(stream["next", "terminated"][t + k]), k + 1)  # fmt: skip
                break
    return out


def test_interleaved_worker_batches_give_each_streams_own_n_step_transitions():
    torch.manual_seed(0)
    streams = [_stream(0, 64, {5: True, 6: False, 20: True, 47: True}, first_traj=0),
               _stream(1, 64, {15: False, 31: True, 40: True}, first_traj=1)]  # fmt: skip
    # batches of 16 in an async order; worker 0's frame 47 ends an episode at a batch boundary
    order = [(0, 0), (1, 0), (1, 1), (0, 1), (0, 2), (1, 2), (1, 3), (0, 3)]
    multistep, got = WorkerMultiStep(N, GAMMA), {}
    for worker, piece in order:
        ready = multistep(streams[worker][16 * piece : 16 * (piece + 1)])
        for frame in [] if ready is None else ready.unbind(0):
            got[float(frame["obs"])] = (float(frame["next", "reward"]), float(frame["next", "obs"]),
                                        bool(frame["next", "terminated"]), int(frame["steps_to_next_obs"]))  # fmt: skip
    expected = {**_brute_force(streams[0]), **_brute_force(streams[1])}
    held_back = set(expected) - set(got)
    assert len(held_back) <= 2 * N, held_back  # each stream's last frames wait for its next batch
    assert set(got) <= set(expected)
    for obs, (reward, next_obs, terminated, steps) in got.items():
        want = expected[obs]
        assert reward == pytest.approx(want[0], rel=1e-5), obs
        assert (next_obs, terminated, steps) == want[1:], obs
    # a window that ends in a crash is terminal: no bootstrap from the terminal observation
    assert got[3.0][2] and got[3.0][3] == 3 and not got[2.0][2]


def test_one_step_returns_the_batch_and_bad_input_is_refused():
    batch = _stream(0, 8, {}, first_traj=0)
    assert WorkerMultiStep(1, GAMMA)(batch) is batch
    with pytest.raises(ValueError, match="n_steps"):
        WorkerMultiStep(0, GAMMA)
    with pytest.raises(ValueError, match=r"\(T,\)"):
        WorkerMultiStep(N, GAMMA)(batch.reshape(2, 4))
    assert [piece.shape for piece in split_streams(batch.reshape(2, 4))] == [torch.Size([4])] * 2
