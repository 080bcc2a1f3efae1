"""Atomic writes of result files: a figure or GIF whose writing fails leaves the previous complete file and
no temporary file behind."""

from __future__ import annotations

import imageio.v2 as imageio
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from abn_torchrl.atomic import copy_atomic, save_figure, write_atomic  # noqa: E402


def test_a_figure_is_written_whole_or_not_at_all(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    png = save_figure(fig, tmp_path / "plots" / "curve.png", dpi=50)
    assert png.read_bytes().startswith(b"\x89PNG")
    before = png.read_bytes()

    def fail(f):
        f.write(b"half a picture")
        raise KeyboardInterrupt  # a kill in the middle of the write

    with pytest.raises(KeyboardInterrupt):
        write_atomic(png, fail)
    assert png.read_bytes() == before
    assert sorted(p.name for p in png.parent.iterdir()) == ["curve.png"]
    plt.close(fig)


def test_a_gif_and_a_copy_go_through_the_atomic_write(tmp_path):
    frames = [np.full((8, 8, 3), 40 * i, np.uint8) for i in range(3)]
    gif = write_atomic(tmp_path / "demo.gif", lambda f: imageio.mimsave(f, frames, format="GIF", duration=250))
    assert len(imageio.mimread(gif)) == 3
    copy = copy_atomic(gif, tmp_path / "copy" / "demo.gif")
    assert copy.read_bytes() == gif.read_bytes() and not list(copy.parent.glob(".*.tmp"))
