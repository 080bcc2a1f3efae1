"""The SAPIEN home: one long-lived scene per process, rebuilt in place when the layout changes."""

from __future__ import annotations

import contextlib
import functools
import math
import os
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import sapien

from abn_torchrl.scene.appearance import Appearance, Surface, apply_camera_noise, apply_depth_noise
from abn_torchrl.scene.layout import Furniture, Layout

FLOOR, WALL, FURNITURE = 0, 1, 2
# SAPIEN's minimal camera shader (40-50 % faster than the default one; its PositionSegmentation picture,
# camera-frame position in mm plus entity id, is what render() reads) without the BRDF lookup table that
# costs every process 6-7 s at its first picture on lavapipe: shaders/README.md
CAMERA_SHADERS = Path(__file__).parent / "shaders" / "camera"
SEMANTIC_CLASSES = ("floor", "wall", "furniture")
SEMANTIC_PALETTE = np.array([[204, 178, 140], [115, 115, 217], [217, 51, 51]], dtype=np.uint8)  # sand, blue, red
SENSORS = ("rgb", "depth", "semantic")
_UPRIGHT = [math.cos(-math.pi / 4), 0.0, math.sin(-math.pi / 4), 0.0]  # cylinders lie along x


@dataclass(frozen=True)
class CameraConfig:
    """The robot's front camera: mounted ``height`` m above the floor, pitched down ``pitch_deg``."""

    image_size: int = 64
    height: float = 0.9
    pitch_deg: float = 25.0
    fov_deg: float = 60.0
    near: float = 0.05
    far: float = 10.0

    def __post_init__(self) -> None:
        if not isinstance(self.image_size, int) or self.image_size <= 0:
            raise ValueError(f"image_size must be a positive integer, got {self.image_size!r}")
        if not 0 < self.fov_deg < 180:
            raise ValueError(f"fov_deg must be in (0, 180), got {self.fov_deg}")
        if not 0 < self.near < self.far:
            raise ValueError(f"need 0 < near < far, got near={self.near}, far={self.far}")


def _box_mesh(half: np.ndarray, tile_m: float) -> tuple[np.ndarray, ...]:
    """A box mesh whose UVs are metric (one texture repeat per ``tile_m``), so textures never stretch."""
    vertices, normals, uvs, triangles = [], [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u_axis, v_axis = [a for a in range(3) if a != axis]
            if sign < 0:
                u_axis, v_axis = v_axis, u_axis
            base = len(vertices)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                corner = np.zeros(3)
                corner[axis] = sign * half[axis]
                corner[u_axis] = du * half[u_axis]
                corner[v_axis] = dv * half[v_axis]
                vertices.append(corner)
                normal = np.zeros(3)
                normal[axis] = sign
                normals.append(normal)
                uvs.append([(corner[u_axis] + half[u_axis]) / tile_m, (corner[v_axis] + half[v_axis]) / tile_m])
            if axis == 1:  # (x, z) spans -y: flip so every face winds counter-clockwise seen from outside
                triangles += [[base, base + 2, base + 1], [base, base + 3, base + 2]]
            else:
                triangles += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    return (
        np.asarray(vertices, np.float32),
        np.asarray(triangles, np.uint32),
        np.asarray(normals, np.float32),
        np.asarray(uvs, np.float32),
    )


@functools.cache
def render_device() -> sapien.render.RenderSystem:
    """A render system held for the whole process.

    SAPIEN drops its compiled pipelines and shared resources when the last render system goes away,
    and the next scene's first picture pays for them again; holding one keeps them for every later scene.

    Mesa's lavapipe rasterises on ``LP_NUM_THREADS`` threads, by default one per core; with one
    env per core (collector workers) that oversubscribes the CPU, and one thread was faster even
    for a single env here (see docs/performance.md). Set the variable yourself to override.
    """
    os.environ.setdefault("LP_NUM_THREADS", "1")
    return sapien.render.RenderSystem()


class HomeRenderer:
    """Renders ego views of a :class:`Layout` from a robot pose.

    The SAPIEN scene and camera live as long as this object; :meth:`load` swaps the layout by
    rebuilding the actors in place (milliseconds), avoiding the first render of a new
    scene; clutter items are entities of their own, replaced without touching the home. Semantic
    ids come from a lookup table from entity id to class filled while building. The last picture's
    positions and entity ids are kept, so asking again about the same pose in the same scene
    (:meth:`entity_view`, :meth:`world_points`) renders nothing.
    """

    def __init__(self, camera: CameraConfig, appearance: Appearance) -> None:
        self.camera_config = camera
        self.appearance = appearance
        sapien.render.set_camera_shader_dir(str(CAMERA_SHADERS))
        render_device()
        self.scene = sapien.Scene()
        self._materials = {role: self._make_material(surface) for role, surface in appearance.surfaces.items()}
        self._palette_materials: dict[tuple[float, float, float], sapien.render.RenderMaterial] = {}
        self._lights: list = []
        self._entities: list[sapien.Entity] = []
        self._clutter_entities: list[sapien.Entity] = []
        self._mapped: Layout | None = None
        self._clutter: tuple[Furniture, ...] = ()
        self._class_of_id = np.full(1, WALL, dtype=np.uint8)  # id 0 (background) counts as wall
        self.layout: Layout | None = None
        self._picture_pose: tuple[float, float, float] | None = None  # where the camera's last picture is from
        self._position: np.ndarray | None = None  # that picture's PositionSegmentation, once fetched
        self.camera = self.scene.add_camera(
            "front", camera.image_size, camera.image_size, math.radians(camera.fov_deg), camera.near, camera.far
        )

    def _make_material(self, surface: Surface) -> sapien.render.RenderMaterial:
        material = sapien.render.RenderMaterial(
            base_color=[*surface.color, 1.0], roughness=surface.roughness, specular=surface.specular
        )
        if surface.texture is not None:
            seed = abs(hash((self.appearance.texture_seed, surface.color))) % (2**32)
            pixels = surface.texture(np.random.default_rng(seed))
            material.base_color_texture = sapien.render.RenderTexture2D(pixels, "R8G8B8A8Unorm", srgb=True)
        return material

    def _add_entity(self, name: str, semantic: int, shapes: list, pose: sapien.Pose) -> sapien.Entity:
        entity = sapien.Entity()
        entity.set_name(name)
        body = sapien.render.RenderBodyComponent()
        for shape in shapes:
            body.attach(shape)
        entity.add_component(body)
        entity.set_pose(pose)
        self.scene.add_entity(entity)
        if entity.per_scene_id >= len(self._class_of_id):
            grown = np.full(2 * entity.per_scene_id + 1, WALL, dtype=np.uint8)
            grown[: len(self._class_of_id)] = self._class_of_id
            self._class_of_id = grown
        self._class_of_id[entity.per_scene_id] = semantic
        return entity

    def _material(self, role: str, variant: int) -> sapien.render.RenderMaterial:
        """The material of ``role``: the appearance's surface, or for a palette role the colour the
        item's ``variant`` picks (made once per colour)."""
        if role not in self.appearance.palettes:
            return self._materials[role]
        color = self.appearance.palette_color(role, variant)
        if color not in self._palette_materials:
            self._palette_materials[color] = self._make_material(Surface(color, roughness=0.7))
        return self._palette_materials[color]

    def _box(self, half: np.ndarray, role: str, local: sapien.Pose, variant: int = 0) -> sapien.render.RenderShape:
        tile_m = self.appearance.surfaces[role].tile_m if role in self.appearance.surfaces else 1.0
        shape = sapien.render.RenderShapeTriangleMesh(*_box_mesh(half, tile_m), self._material(role, variant))
        shape.local_pose = local
        return shape

    def load(self, layout: Layout) -> None:
        """Make ``layout`` the scene's content. Only what changed is rebuilt: a new episode's clutter
        in the same home replaces the clutter entities alone."""
        if layout == self.layout:
            return
        self._picture_pose = None
        if layout.mapped() != self._mapped:
            self._build_home(layout.mapped())
            self._set_clutter(())
        if layout.clutter != self._clutter:
            self._set_clutter(layout.clutter)
        self.layout = layout

    @property
    def clutter_entity_ids(self) -> tuple[int, ...]:
        """Per-scene entity ids of the clutter items, in ``layout.clutter`` order (the segmentation's
        channel 1 holds them), for finding each item's pixels."""
        return tuple(entity.per_scene_id for entity in self._clutter_entities)

    def move_clutter(self, index: int, item: Furniture) -> None:
        """Put clutter item ``index`` where ``item`` stands (the same kind, size and colours: a walker's next
        pose); the next picture shows it there."""
        placed = self._clutter[index]
        if (item.kind, item.size) != (placed.kind, placed.size):
            raise ValueError(f"move_clutter moves clutter item {index} (a {placed.kind} of size {placed.size}), "
                             f"got a {item.kind} of size {item.size}")  # fmt: skip
        self._clutter_entities[index].set_pose(sapien.Pose([*item.position, 0.0], _yaw_quat(item.yaw)))
        self._clutter = (*self._clutter[:index], item, *self._clutter[index + 1 :])
        self.layout = replace(self.layout, clutter=self._clutter)  # loading the episode's layout again puts it back
        self._picture_pose = None

    @contextlib.contextmanager
    def clutter_hidden(self, indices: Iterable[int] | None = None):
        """Render as if the clutter items ``indices`` (all by default) were not there: they are moved
        under the floor for the block, then put back (no rebuild, ids unchanged)."""
        chosen = range(len(self._clutter_entities)) if indices is None else indices
        entities = [self._clutter_entities[i] for i in chosen]
        poses = [entity.get_pose() for entity in entities]
        self._picture_pose = None
        try:
            for entity, pose in zip(entities, poses, strict=True):
                entity.set_pose(sapien.Pose([pose.p[0], pose.p[1], -50.0], pose.q))
            yield
        finally:
            self._picture_pose = None
            for entity, pose in zip(entities, poses, strict=True):
                entity.set_pose(pose)

    def classes_of(self, ids: np.ndarray) -> np.ndarray:
        """The semantic class (uint8, :data:`SEMANTIC_CLASSES` order) of each per-scene entity id in ``ids``."""
        return self._class_of_id[ids]

    def entity_view(self, pose: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """Per-pixel entity ids (H, W) and noise-free depth (H, W) in metres from robot ``pose``."""
        position = self._position_picture(pose)
        return position[..., 3].astype(np.int64), np.clip(position[..., 2] * -1e-3, 0.0, self.camera_config.far)

    def world_points(self) -> np.ndarray:
        """World-frame xyz (N, 3) in metres of the pixels of the last picture (``render`` or ``entity_view``
        took it) that hit a surface."""
        if self._picture_pose is None:
            raise RuntimeError("world_points() needs a picture of this scene: call render() or entity_view() first")
        local = self._position_picture(self._picture_pose)[..., :3].reshape(-1, 3)
        local = local[local[:, 2] != 0] * 1e-3
        model = self.camera.get_model_matrix()
        return local @ model[:3, :3].T + model[:3, 3]

    def _position_picture(self, pose: tuple[float, float, float]) -> np.ndarray:
        """The ``PositionSegmentation`` picture from ``pose``: the kept one if the last picture of this scene
        was taken there."""
        if self._picture_pose != tuple(pose):
            self._take_picture(pose)
        if self._position is None:
            self._position = self.camera.get_picture("PositionSegmentation")
        return self._position

    def _take_picture(self, pose: tuple[float, float, float]) -> sapien.render.RenderCameraComponent:
        if self.layout is None:
            raise RuntimeError("call load(layout) before render()")
        x, y, yaw = pose
        cam = self.camera_config
        self.camera.set_entity_pose(sapien.Pose([x, y, cam.height], _yaw_pitch_quat(yaw, math.radians(cam.pitch_deg))))
        self.scene.update_render()
        self.camera.take_picture()
        self._picture_pose, self._position = tuple(pose), None
        return self.camera

    def _build_home(self, layout: Layout) -> None:
        for entity in self._entities:
            self.scene.remove_entity(entity)
        for light in self._lights:
            self.scene.remove_light(light)
        self._entities, self._lights = [], []
        sx, sy = layout.size
        margin, slab = layout.wall_thickness + 0.05, 0.05
        self._entities.append(self._add_entity(
            "floor", FLOOR,
            [self._box(np.array([sx / 2 + margin, sy / 2 + margin, slab / 2]), "floor", sapien.Pose())],
            sapien.Pose([sx / 2, sy / 2, -slab / 2]),
        ))  # fmt: skip
        self._entities.append(self._add_entity(
            "ceiling", WALL,
            [self._box(np.array([sx / 2 + margin, sy / 2 + margin, slab / 2]), "ceiling", sapien.Pose())],
            sapien.Pose([sx / 2, sy / 2, layout.wall_height + slab / 2]),
        ))  # fmt: skip
        for i, box in enumerate(layout.wall_boxes()):
            cx, cy, hx, hy, yaw = box.rect
            half = np.array([hx, hy, (box.z1 - box.z0) / 2])
            pose = sapien.Pose([cx, cy, (box.z0 + box.z1) / 2], _yaw_quat(yaw))
            self._entities.append(self._add_entity(f"wall_{i}", WALL, [self._box(half, "wall", sapien.Pose())], pose))
        self._entities += [self._add_item(f"{item.kind}_{i}", item) for i, item in enumerate(layout.furniture)]
        self._set_lights(layout)
        self._mapped = layout

    def _set_clutter(self, clutter: tuple[Furniture, ...]) -> None:
        for entity in self._clutter_entities:
            self.scene.remove_entity(entity)
        self._clutter_entities = [self._add_item(f"clutter_{item.kind}_{i}", item) for i, item in enumerate(clutter)]
        self._clutter = clutter

    def _add_item(self, name: str, item: Furniture) -> sapien.Entity:
        shapes = []
        for part in item.parts():
            if part.shape == "box":
                shapes.append(self._box(np.asarray(part.half), part.material, sapien.Pose(part.center), item.variant))
                continue
            material = self._material(part.material, item.variant)
            if part.shape == "cylinder":
                shape = sapien.render.RenderShapeCylinder(part.half[0], part.half[2], material)
                shape.local_pose = sapien.Pose(part.center, _UPRIGHT)
            else:
                shape = sapien.render.RenderShapeSphere(part.half[0], material)
                shape.local_pose = sapien.Pose(part.center)
            shapes.append(shape)
        return self._add_entity(name, FURNITURE, shapes, sapien.Pose([*item.position, 0.0], _yaw_quat(item.yaw)))

    def _set_lights(self, layout: Layout) -> None:
        appearance = self.appearance
        self.scene.set_ambient_light(list(appearance.ambient))
        for direction, color in appearance.directional:
            self._lights.append(self.scene.add_directional_light(list(direction), list(color), shadow=False))
        for (fx, fy, z), color in appearance.point_lights:
            position = [fx * layout.size[0], fy * layout.size[1], min(z, layout.wall_height - 0.1)]
            self._lights.append(self.scene.add_point_light(position, list(color), shadow=False))

    def render(
        self, pose: tuple[float, float, float], sensors: tuple[str, ...], rng: np.random.Generator | None = None
    ) -> dict[str, np.ndarray]:
        """Ego views from robot pose (x, y, yaw) for the requested ``sensors``.

        Returns ``rgb`` uint8 (H, W, 3), ``depth`` float32 (1, H, W) in metres and ``semantic``
        uint8 (H, W) with 0 floor, 1 wall, 2 furniture, each only if requested. The appearance's
        camera and depth noise are drawn from ``rng``.
        """
        if not sensors:
            if self.layout is None:
                raise RuntimeError("call load(layout) before render()")
            return {}
        self._take_picture(pose)
        cam = self.camera_config
        out = {}
        if "rgb" in sensors:
            rgb = self.camera.get_picture("Color")[..., :3]
            if not self.appearance.camera_noise.is_identity:
                rgb = apply_camera_noise(rgb, self.appearance.camera_noise, rng or np.random.default_rng())
            out["rgb"] = (rgb * 255 + 0.5).astype(np.uint8)
        if "depth" in sensors or "semantic" in sensors:
            position = self._position_picture(pose)
            if "semantic" in sensors:
                out["semantic"] = self._class_of_id[position[..., 3]]
            if "depth" in sensors:
                depth = np.clip(position[..., 2] * -1e-3, 0.0, cam.far).astype(np.float32)
                if not self.appearance.depth_noise.is_identity:
                    depth = apply_depth_noise(depth, self.appearance.depth_noise, rng or np.random.default_rng())
                out["depth"] = depth[None]
        return out


def _yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _yaw_pitch_quat(yaw: float, pitch_down: float) -> list[float]:
    """wxyz quaternion of a rotation by ``yaw`` about z, then ``pitch_down`` about the new y axis."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch_down / 2), math.sin(pitch_down / 2)
    return [cy * cp, -sy * sp, cy * sp, sy * cp]
