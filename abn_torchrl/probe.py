"""``python -m abn_torchrl.probe``: check that SAPIEN can render here, or say what is missing."""

from __future__ import annotations

import subprocess
import sys

FIX = (
    "SAPIEN renders through Vulkan; on a CPU-only Debian 12 machine that is Mesa's lavapipe, and only\n"
    "Mesa >= 23 works (Debian 12's own Mesa 22.3 lacks descriptorBindingPartiallyBound).\n"
    "Fix: run `sudo bash scripts/install_vulkan_driver.sh` once (it installs mesa-vulkan-drivers and\n"
    "libvulkan1 from bookworm-backports), or install a Vulkan driver for your GPU."
)


def mesa_version() -> str:
    try:
        result = subprocess.run(
            ["dpkg-query", "-W", "-f=${Version}", "mesa-vulkan-drivers"], capture_output=True, text=True, check=False
        )
    except FileNotFoundError:
        return "unknown (no dpkg)"
    return result.stdout.strip() or "not installed"


def probe() -> str | None:
    """Render one tiny picture; return None on success or the error text."""
    try:
        import sapien

        from abn_torchrl.scene.renderer import CAMERA_SHADERS

        sapien.render.set_camera_shader_dir(str(CAMERA_SHADERS))
        scene = sapien.Scene()
        builder = scene.create_actor_builder()
        builder.add_box_visual(half_size=[0.5, 0.5, 0.5])
        builder.build_static().set_pose(sapien.Pose([2.0, 0.0, 0.0]))
        camera = scene.add_camera("probe", 8, 8, 1.0, 0.05, 10.0)
        scene.update_render()
        camera.take_picture()
        if not (camera.get_picture("PositionSegmentation")[..., 3] > 0).any():
            return "the probe picture is empty: the renderer ran but drew nothing"
    except Exception as err:  # noqa: BLE001 - any failure here means "cannot render"
        return f"{type(err).__name__}: {err}"
    return None


def main() -> int:
    error = probe()
    if error is None:
        print(f"render probe: SAPIEN renders on this machine (mesa-vulkan-drivers {mesa_version()})")
        return 0
    print(
        f"render probe FAILED: SAPIEN could not render ({error}).\nmesa-vulkan-drivers: {mesa_version()}.\n{FIX}",
        file=sys.stderr,
    )
    return 1


if __name__ == "__main__":
    sys.exit(main())
