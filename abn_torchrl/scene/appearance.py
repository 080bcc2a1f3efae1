"""Appearances of the home: procedural textures, colours, lights and camera noise.

``sim`` is the training look. ``real`` is the held-out look that stands in for the real room in
the sim-to-real proxy: other textures and colours, warmer and dimmer light from elsewhere, and a
noisy camera. Textures are generated here from seeds; nothing is downloaded.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import gaussian_filter

TextureFn = Callable[[np.random.Generator], np.ndarray]
TEXTURE_PIXELS = 128


def _tileable_noise(rng: np.random.Generator, cells: int, size: int = TEXTURE_PIXELS) -> np.ndarray:
    """Smooth periodic noise in [0, 1] of shape (size, size): a coarse random grid, upsampled with wrap."""
    coarse = rng.random((cells, cells))
    t = np.arange(size) * cells / size
    i0 = np.floor(t).astype(int)
    f = t - i0
    f = f * f * (3 - 2 * f)
    i1 = (i0 + 1) % cells
    rows = coarse[i0] * (1 - f)[:, None] + coarse[i1] * f[:, None]
    return rows[:, i0] * (1 - f)[None, :] + rows[:, i1] * f[None, :]


def _rgba(rgb: np.ndarray) -> np.ndarray:
    rgb = np.clip(rgb, 0.0, 1.0)
    alpha = np.ones((*rgb.shape[:2], 1))
    return (np.concatenate([rgb, alpha], axis=-1) * 255).astype(np.uint8)


def _tint(shade: np.ndarray, color: tuple[float, float, float]) -> np.ndarray:
    return shade[..., None] * np.asarray(color)[None, None, :]


def planks(color: tuple[float, float, float], n_planks: int = 4, contrast: float = 0.25) -> TextureFn:
    """Wooden planks along the texture's u axis: per-plank tone, grain streaks, seams and butt joints."""

    def make(rng: np.random.Generator) -> np.ndarray:
        size = TEXTURE_PIXELS
        v = np.arange(size)[:, None] * n_planks / size
        u = np.arange(size)[None, :] / size
        plank = np.floor(v).astype(int) % n_planks
        joint = rng.random(n_planks)[plank]
        tone = 1 - contrast / 2 + contrast * rng.random(n_planks)[plank]
        streaks = 0.9 + 0.1 * _tileable_noise(rng, 32)[:, :1] * (0.8 + 0.4 * _tileable_noise(rng, 4))
        seam = np.where(((v % 1) < 0.05) | (np.abs(u - joint) < 0.006), 0.62, 1.0)
        return _rgba(_tint(tone * streaks * seam, color))

    return make


def plaster(color: tuple[float, float, float], roughness: float = 0.08) -> TextureFn:
    """Painted plaster: low-frequency blotches plus fine grit."""

    def make(rng: np.random.Generator) -> np.ndarray:
        shade = 1 - roughness + roughness * (_tileable_noise(rng, 6) + 0.5 * _tileable_noise(rng, 32))
        return _rgba(_tint(shade, color))

    return make


def weave(color: tuple[float, float, float], period: int = 4) -> TextureFn:
    """Woven fabric: a fine over-under pattern with slow colour drift."""

    def make(rng: np.random.Generator) -> np.ndarray:
        size = TEXTURE_PIXELS
        u, v = np.meshgrid(np.arange(size), np.arange(size))
        pattern = 0.9 + 0.1 * (((u // period) + (v // period)) % 2)
        return _rgba(_tint(pattern * (0.9 + 0.2 * _tileable_noise(rng, 8)), color))

    return make


def tiles(color: tuple[float, float, float], grout: tuple[float, float, float], n: int = 2) -> TextureFn:
    """Square tiles with grout lines and slightly varying tone."""

    def make(rng: np.random.Generator) -> np.ndarray:
        size = TEXTURE_PIXELS
        u, v = np.meshgrid(np.arange(size) * n / size, np.arange(size) * n / size)
        tone = 0.92 + 0.16 * rng.random((n, n))[v.astype(int), u.astype(int)]
        rgb = _tint(tone * (0.95 + 0.1 * _tileable_noise(rng, 16)), color)
        line = ((u % 1) < 0.04) | ((v % 1) < 0.04)
        rgb[line] = grout
        return _rgba(rgb)

    return make


def stripes(color_a: tuple[float, float, float], color_b: tuple[float, float, float], n: int = 6) -> TextureFn:
    """Striped wallpaper along the texture's u axis."""

    def make(rng: np.random.Generator) -> np.ndarray:
        size = TEXTURE_PIXELS
        band = (np.floor(np.arange(size) * n / size).astype(int) % 2)[None, :].repeat(size, 0)
        rgb = np.where(band[..., None] == 0, np.asarray(color_a), np.asarray(color_b))
        return _rgba(rgb * (0.95 + 0.1 * _tileable_noise(rng, 12))[..., None])

    return make


def spines(palette: list[tuple[float, float, float]], n: int = 16) -> TextureFn:
    """Book spines: vertical bands of random colours from ``palette``."""

    def make(rng: np.random.Generator) -> np.ndarray:
        size = TEXTURE_PIXELS
        picks = np.asarray(palette)[rng.integers(len(palette), size=n)]
        band = np.floor(np.arange(size) * n / size).astype(int)
        rgb = picks[band][None, :, :].repeat(size, 0)
        return _rgba(rgb * (0.85 + 0.15 * _tileable_noise(rng, 8))[..., None])

    return make


def speckle(color: tuple[float, float, float], amount: float = 0.35, cells: int = 24) -> TextureFn:
    """Irregular speckle, for foliage and carpet."""

    def make(rng: np.random.Generator) -> np.ndarray:
        shade = 1 - amount + amount * 2 * _tileable_noise(rng, cells) * _tileable_noise(rng, cells // 3)
        return _rgba(_tint(shade, color))

    return make


@dataclass(frozen=True)
class Surface:
    """A material role: a plain colour, or a texture tiled every ``tile_m`` metres."""

    color: tuple[float, float, float]
    texture: TextureFn | None = None
    tile_m: float = 1.0
    roughness: float = 0.8
    specular: float = 0.2


@dataclass(frozen=True)
class CameraNoise:
    """Post-render camera model: exposure and per-channel gain, Gaussian blur, read noise and vignetting."""

    exposure: float = 1.0
    gain: tuple[float, float, float] = (1.0, 1.0, 1.0)
    blur_sigma_px: float = 0.0
    noise_std: float = 0.0
    vignette: float = 0.0

    @property
    def is_identity(self) -> bool:
        return self == CameraNoise()


@dataclass(frozen=True)
class DepthNoise:
    """Depth sensor model: noise growing with distance, dropout at depth edges and beyond range."""

    std_per_m2: float = 0.0
    max_range_m: float = float("inf")
    edge_dropout_m: float = float("inf")

    @property
    def is_identity(self) -> bool:
        return self == DepthNoise()


@dataclass(frozen=True)
class Appearance:
    """Everything that changes how the home looks but not where anything is."""

    name: str
    surfaces: dict[str, Surface]
    ambient: tuple[float, float, float]
    directional: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...]
    point_lights: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = ()
    camera_noise: CameraNoise = field(default_factory=CameraNoise)
    depth_noise: DepthNoise = field(default_factory=DepthNoise)
    texture_seed: int = 0
    palettes: dict[str, tuple[tuple[float, float, float], ...]] = field(default_factory=dict)

    def palette_color(self, role: str, variant: int) -> tuple[float, float, float]:
        """The colour of palette ``role`` for an item's ``variant``: a stable pick per (role, variant),
        so the parts of one item get independent colours and the same item looks the same everywhere."""
        palette = self.palettes[role]
        return palette[zlib.crc32(f"{role}:{variant}".encode()) % len(palette)]


SIM = Appearance(
    name="sim",
    surfaces={
        "floor": Surface((0.72, 0.55, 0.38), planks((0.72, 0.55, 0.38)), tile_m=1.2),
        "wall": Surface((0.86, 0.85, 0.80), plaster((0.86, 0.85, 0.80)), tile_m=2.0),
        "ceiling": Surface((0.95, 0.95, 0.95)),
        "wood": Surface((0.62, 0.45, 0.28), planks((0.62, 0.45, 0.28), n_planks=6, contrast=0.1), tile_m=0.6),
        "dark_wood": Surface((0.36, 0.24, 0.15), planks((0.36, 0.24, 0.15), n_planks=6, contrast=0.1), tile_m=0.6),
        "fabric": Surface((0.30, 0.42, 0.62), weave((0.30, 0.42, 0.62)), tile_m=0.3),
        "bedding": Surface((0.90, 0.88, 0.82), weave((0.90, 0.88, 0.82), period=6), tile_m=0.5),
        "books": Surface(
            (0.5, 0.3, 0.3),
            spines([(0.7, 0.2, 0.2), (0.2, 0.4, 0.7), (0.85, 0.75, 0.3), (0.2, 0.55, 0.3), (0.9, 0.9, 0.85)]),
            tile_m=0.5,
        ),
        "metal": Surface((0.55, 0.56, 0.58), roughness=0.3, specular=0.6),
        "glass": Surface((0.55, 0.70, 0.75), roughness=0.1, specular=0.8),
        "screen": Surface((0.05, 0.05, 0.07), roughness=0.2, specular=0.7),
        "lampshade": Surface((0.95, 0.90, 0.75)),
        "ceramic": Surface((0.80, 0.45, 0.30), roughness=0.5),
        "foliage": Surface((0.25, 0.50, 0.20), speckle((0.25, 0.50, 0.20)), tile_m=0.3),
    },
    ambient=(0.45, 0.45, 0.45),
    directional=(((0.3, 0.5, -1.0), (0.65, 0.65, 0.62)),),
    palettes={
        "cardboard": ((0.72, 0.55, 0.34), (0.64, 0.48, 0.30), (0.80, 0.66, 0.45), (0.90, 0.88, 0.84)),
        "tape": ((0.85, 0.75, 0.50), (0.70, 0.62, 0.45), (0.30, 0.45, 0.75)),
        "basket": ((0.85, 0.85, 0.82), (0.30, 0.55, 0.75), (0.75, 0.60, 0.40), (0.35, 0.35, 0.38)),
        "clothing": ((0.80, 0.20, 0.25), (0.25, 0.30, 0.60), (0.90, 0.90, 0.90), (0.40, 0.60, 0.35)),
        "suitcase": ((0.15, 0.15, 0.18), (0.55, 0.10, 0.12), (0.15, 0.35, 0.60), (0.65, 0.65, 0.70)),
        "handle": ((0.20, 0.20, 0.22), (0.55, 0.56, 0.58)),
        "chair_paint": ((0.62, 0.45, 0.28), (0.90, 0.90, 0.88), (0.15, 0.15, 0.15), (0.30, 0.50, 0.45)),
        "shirt": ((0.80, 0.25, 0.20), (0.20, 0.40, 0.70), (0.95, 0.95, 0.92), (0.30, 0.55, 0.30), (0.90, 0.75, 0.25)),
        "trousers": ((0.15, 0.20, 0.35), (0.25, 0.25, 0.25), (0.55, 0.45, 0.35), (0.10, 0.10, 0.12)),
        "skin": ((0.93, 0.78, 0.65), (0.78, 0.58, 0.42), (0.55, 0.38, 0.26), (0.36, 0.24, 0.16)),
        "hair": ((0.10, 0.08, 0.06), (0.35, 0.22, 0.12), (0.75, 0.60, 0.35), (0.55, 0.55, 0.55)),
    },
)

REAL = Appearance(
    name="real",
    surfaces={
        "floor": Surface((0.78, 0.76, 0.72), tiles((0.78, 0.76, 0.72), grout=(0.45, 0.43, 0.40)), tile_m=1.2),
        "wall": Surface((0.78, 0.82, 0.74), stripes((0.80, 0.84, 0.76), (0.70, 0.76, 0.66)), tile_m=1.5),
        "ceiling": Surface((0.90, 0.88, 0.84)),
        "wood": Surface((0.80, 0.68, 0.50), planks((0.80, 0.68, 0.50), n_planks=3, contrast=0.15), tile_m=0.8),
        "dark_wood": Surface((0.20, 0.18, 0.17), speckle((0.20, 0.18, 0.17), amount=0.1), tile_m=0.5),
        "fabric": Surface((0.55, 0.30, 0.22), weave((0.55, 0.30, 0.22), period=8), tile_m=0.5),
        "bedding": Surface((0.45, 0.55, 0.65), stripes((0.45, 0.55, 0.65), (0.85, 0.85, 0.85), n=8), tile_m=0.6),
        "books": Surface(
            (0.4, 0.4, 0.4),
            spines([(0.1, 0.1, 0.1), (0.6, 0.6, 0.55), (0.5, 0.15, 0.4), (0.9, 0.5, 0.1)]),
            tile_m=0.4,
        ),
        "metal": Surface((0.25, 0.25, 0.27), roughness=0.4, specular=0.5),
        "glass": Surface((0.30, 0.32, 0.30), roughness=0.2, specular=0.6),
        "screen": Surface((0.12, 0.14, 0.20), roughness=0.2, specular=0.7),
        "lampshade": Surface((0.85, 0.80, 0.95)),
        "ceramic": Surface((0.92, 0.92, 0.90), roughness=0.3),
        "foliage": Surface((0.40, 0.55, 0.15), speckle((0.40, 0.55, 0.15), amount=0.5, cells=12), tile_m=0.4),
    },
    ambient=(0.30, 0.27, 0.22),
    directional=(((-0.6, -0.3, -0.8), (0.85, 0.72, 0.55)),),
    point_lights=(((0.5, 0.5, 2.2), (1.2, 1.0, 0.75)),),
    camera_noise=CameraNoise(exposure=0.9, gain=(1.08, 1.0, 0.88), blur_sigma_px=0.7, noise_std=0.03, vignette=0.3),
    depth_noise=DepthNoise(std_per_m2=0.006, max_range_m=6.0, edge_dropout_m=0.25),
    texture_seed=1,
    palettes={
        "cardboard": ((0.60, 0.45, 0.30), (0.78, 0.62, 0.42), (0.52, 0.40, 0.28)),
        "tape": ((0.90, 0.85, 0.70), (0.75, 0.20, 0.15)),
        "basket": ((0.95, 0.95, 0.95), (0.60, 0.30, 0.55), (0.55, 0.45, 0.30), (0.20, 0.45, 0.35)),
        "clothing": ((0.95, 0.60, 0.20), (0.50, 0.50, 0.75), (0.20, 0.20, 0.22), (0.85, 0.40, 0.55)),
        "suitcase": ((0.80, 0.60, 0.20), (0.25, 0.25, 0.30), (0.40, 0.15, 0.40), (0.85, 0.85, 0.88)),
        "handle": ((0.10, 0.10, 0.10), (0.70, 0.70, 0.72)),
        "chair_paint": ((0.80, 0.68, 0.50), (0.55, 0.15, 0.15), (0.25, 0.30, 0.45), (0.95, 0.95, 0.95)),
        "shirt": ((0.15, 0.15, 0.18), (0.60, 0.75, 0.85), (0.70, 0.30, 0.50), (0.85, 0.80, 0.70), (0.25, 0.45, 0.25)),
        "trousers": ((0.30, 0.35, 0.50), (0.50, 0.40, 0.30), (0.20, 0.20, 0.20), (0.70, 0.65, 0.55)),
        "skin": ((0.90, 0.74, 0.62), (0.70, 0.50, 0.36), (0.48, 0.32, 0.22), (0.30, 0.20, 0.14)),
        "hair": ((0.05, 0.05, 0.05), (0.45, 0.30, 0.15), (0.85, 0.75, 0.50), (0.70, 0.70, 0.70)),
    },
)

APPEARANCES = {appearance.name: appearance for appearance in (SIM, REAL)}


def get_appearance(name: str) -> Appearance:
    if name not in APPEARANCES:
        raise ValueError(f"unknown appearance {name!r}; choose one of {sorted(APPEARANCES)}")
    return APPEARANCES[name]


def apply_camera_noise(rgb: np.ndarray, noise: CameraNoise, rng: np.random.Generator) -> np.ndarray:
    """Apply the camera model to a float RGB image (H, W, 3) in [0, 1]; returns float in [0, 1]."""
    if noise.is_identity:
        return rgb
    out = rgb * noise.exposure * np.asarray(noise.gain)
    if noise.blur_sigma_px > 0:  # reaching int(3 sigma) pixels, at least 1; the border pixel repeated
        radius = max(1, int(3 * noise.blur_sigma_px))
        out = gaussian_filter(out, noise.blur_sigma_px, mode="nearest", radius=radius, axes=(0, 1))
    if noise.vignette > 0:
        h, w = out.shape[:2]
        yy, xx = np.meshgrid(np.linspace(-1, 1, h), np.linspace(-1, 1, w), indexing="ij")
        out = out * (1 - noise.vignette * (xx**2 + yy**2) / 2)[..., None]
    if noise.noise_std > 0:
        out = out + rng.normal(0.0, noise.noise_std, size=out.shape)
    return np.clip(out, 0.0, 1.0)


def apply_depth_noise(depth: np.ndarray, noise: DepthNoise, rng: np.random.Generator) -> np.ndarray:
    """Apply the depth sensor model to depth (H, W) in metres; missing pixels read 0."""
    if noise.is_identity:
        return depth
    out = depth + rng.normal(0.0, 1.0, size=depth.shape) * noise.std_per_m2 * depth**2
    missing = depth > noise.max_range_m
    if np.isfinite(noise.edge_dropout_m):
        jump = np.zeros_like(depth, dtype=bool)
        jump[:, 1:] |= np.abs(np.diff(depth, axis=1)) > noise.edge_dropout_m
        jump[1:, :] |= np.abs(np.diff(depth, axis=0)) > noise.edge_dropout_m
        missing |= jump & (rng.random(depth.shape) < 0.7)
    out[missing] = 0.0
    return np.maximum(out, 0.0).astype(np.float32)
