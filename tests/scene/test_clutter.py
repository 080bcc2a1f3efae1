"""Clutter kinds: rendered by every sensor as furniture, colours from each appearance's palettes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from abn_torchrl.scene import FURNITURE, CameraConfig, HomeRenderer, get_appearance, load_layout
from abn_torchrl.scene.clutter import CLUTTER_KINDS
from abn_torchrl.scene.layout import Furniture, items_footprints

VIEW = (1.2, 2.5, 0.0)  # 1.3 m in front of an item at (2.5, 2.5)


def item(kind: str, variant: int = 0) -> Furniture:
    spec = CLUTTER_KINDS[kind]
    return Furniture(kind, (2.5, 2.5), 0.4, tuple((np.add(spec.size_min, spec.size_max) / 2).tolist()), variant)


@pytest.fixture(scope="module")
def empty_room():
    return load_layout("empty_room")


@pytest.fixture(scope="module", params=["sim", "real"])
def renderer(request):
    return HomeRenderer(CameraConfig(image_size=32), get_appearance(request.param))


def test_every_kind_has_the_required_kinds_and_a_footprint():
    assert {"carton_box", "laundry_basket", "suitcase", "pulled_out_chair", "person"} <= set(CLUTTER_KINDS)
    for kind in CLUTTER_KINDS:
        footprints = items_footprints((item(kind),), height=1.0)
        assert len(footprints.rects) + len(footprints.circles) > 0, kind
        assert footprints.clearance(np.array([2.5, 2.5]))[0] == 0.0  # the item's centre is inside it


@pytest.mark.parametrize("kind", list(CLUTTER_KINDS))
def test_clutter_is_seen_by_every_sensor_as_furniture(renderer, empty_room, kind):
    renderer.load(empty_room)
    bare = renderer.render(VIEW, ("rgb", "depth", "semantic"), rng=np.random.default_rng(0))
    renderer.load(dataclasses.replace(empty_room, clutter=(item(kind),)))
    seen = renderer.render(VIEW, ("rgb", "depth", "semantic"), rng=np.random.default_rng(0))
    mask = seen["semantic"] == FURNITURE
    assert mask.sum() > 20 and FURNITURE not in bare["semantic"]
    nearer = seen["depth"][0][mask] < bare["depth"][0][mask] - 0.02  # than the floor or wall behind it
    # all but where it stands on the floor, less the real look's depth noise and dropout (0.77-0.90 over 20 seeds)
    assert nearer.mean() > 0.7
    assert np.abs(seen["rgb"][mask].astype(int) - bare["rgb"][mask].astype(int)).mean() > 5


def test_variants_pick_other_colours_and_appearances_differ(empty_room):
    sim, real = get_appearance("sim"), get_appearance("real")
    colours = {sim.palette_color("suitcase", variant) for variant in range(40)}
    assert len(colours) == len(sim.palettes["suitcase"])
    assert sim.palette_color("suitcase", 3) == sim.palette_color("suitcase", 3)
    assert set(sim.palettes["shirt"]) != set(real.palettes["shirt"])


def test_new_clutter_replaces_only_the_clutter_entities(empty_room):
    renderer = HomeRenderer(CameraConfig(image_size=16), get_appearance("sim"))
    renderer.load(dataclasses.replace(empty_room, clutter=(item("carton_box"),)))
    home_ids = {e.per_scene_id for e in renderer.scene.entities} - set(renderer.clutter_entity_ids)
    first = renderer.clutter_entity_ids
    renderer.load(dataclasses.replace(empty_room, clutter=(item("person"), item("suitcase", 1))))
    assert {e.per_scene_id for e in renderer.scene.entities} - set(renderer.clutter_entity_ids) == home_ids
    assert len(renderer.clutter_entity_ids) == 2 and not set(first) & set(renderer.clutter_entity_ids)
    renderer.load(empty_room)
    assert renderer.clutter_entity_ids == ()
    assert FURNITURE not in renderer.render(VIEW, ("semantic",))["semantic"]
