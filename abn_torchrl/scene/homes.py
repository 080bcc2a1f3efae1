"""Homes by name: a layout file is one home, a generator file (``generator: procedural``) a pool."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

from abn_torchrl.scene.layout import Layout, LayoutError, parse_layout, read_scene_file, resolve_scene_path
from abn_torchrl.scene.procedural import ProceduralConfig, generate_pool

GENERATORS = ("procedural",)


def load_homes(name_or_path: str | Path) -> list[Layout]:
    """The homes a scene file stands for: ``[layout]`` for a layout file, the generated pool for a
    generator file. Raises :class:`LayoutError` naming the file and the problem. Layouts are
    immutable, so a file is read and generated once per process (again only if it changes)."""
    path = resolve_scene_path(name_or_path)
    return list(_load_homes(str(path), path.stat().st_mtime_ns))


@functools.cache
def _load_homes(path_name: str, mtime_ns: int) -> tuple[Layout, ...]:
    data, path = read_scene_file(path_name)
    if not (isinstance(data, dict) and "generator" in data):
        return (parse_layout(data, source=str(path)),)
    options = dict(data)
    generator = options.pop("generator")
    if generator not in GENERATORS:
        raise LayoutError(f"{path}: unknown generator {generator!r}; choose one of {list(GENERATORS)}")
    name = str(options.pop("name", path.stem))
    known = {f.name for f in dataclasses.fields(ProceduralConfig)}
    unknown = sorted(set(options) - known)
    if unknown:
        raise LayoutError(f"{path}: unknown keys {unknown}; known keys: {sorted(known)}")
    try:
        config = ProceduralConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in options.items()})
    except (TypeError, ValueError) as err:
        raise LayoutError(f"{path}: {err}") from None
    return tuple(generate_pool(name, config, source=str(path)))
