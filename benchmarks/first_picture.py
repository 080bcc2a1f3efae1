"""The first picture of a fresh process, side by side in one run: the shipped camera shader pack
(SAPIEN's minimal one without the BRDF lookup table, abn_torchrl/scene/shaders/README.md) against
SAPIEN's own minimal pack.

    python benchmarks/first_picture.py [--repeats 5]

Each repeat starts one fresh Python process per pack (alternating, so a change in the machine's load
hits both) that imports the renderer, builds a HomeRenderer and times its first render of a home, then
a second one. Every new process pays the first picture: each collector worker, evaluation and test
process. Medians and their ratio.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import sys

CHILD = """
import json, sys, time
started = time.perf_counter()
from pathlib import Path
import sapien
from abn_torchrl.scene import renderer
from abn_torchrl.scene import CameraConfig, HomeRenderer, load_layout
from abn_torchrl.scene.appearance import SIM
if sys.argv[1] == "sapien":
    renderer.CAMERA_SHADERS = Path(sapien.__file__).parent / "vulkan_shader" / "minimal"
imported = time.perf_counter()
home = HomeRenderer(CameraConfig(image_size=64), SIM)
home.load(load_layout("living_room"))
built = time.perf_counter()
home.render((3.5, 3.0, 0.5), ("rgb", "semantic"))
first = time.perf_counter()
home.render((1.0, 1.0, 2.0), ("rgb", "semantic"))
second = time.perf_counter()
print(json.dumps({"imports_s": imported - started, "build_s": built - imported, "first_picture_s": first - built,
                  "second_picture_s": second - first}))
"""
PACKS = ("shipped", "sapien")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    runs: dict[str, list[dict]] = {pack: [] for pack in PACKS}
    for _ in range(args.repeats):
        for pack in PACKS:
            done = subprocess.run([sys.executable, "-c", CHILD, pack], capture_output=True, text=True, check=True)
            runs[pack].append(json.loads(done.stdout.strip().splitlines()[-1]))
    print(f"machine: {platform.node()}, {args.repeats} fresh processes per pack, medians")
    medians = {pack: {key: statistics.median(r[key] for r in rows) for key in rows[0]} for pack, rows in runs.items()}
    for pack, m in medians.items():
        print(f"{pack:8s} " + "  ".join(f"{key} {value:.3f}" for key, value in m.items()))
    ratio = medians["sapien"]["first_picture_s"] / medians["shipped"]["first_picture_s"]
    print(f"first picture: SAPIEN's minimal pack / the shipped pack = {ratio:.1f}x")


if __name__ == "__main__":
    main()
