"""The config groups' schemas: types and unknown keys stop Hydra's composition, ranges stop the app before
any work, and every app names the bad key in one line."""

from __future__ import annotations

import dataclasses
import importlib
import re
import sys
import typing

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from abn_torchrl.app import check_config
from abn_torchrl.config import ConfigError, compose_app
from abn_torchrl.envs.clutter import ClutterConfig
from abn_torchrl.envs.core import HomeNavConfig, Rewards
from abn_torchrl.envs.factory import TRANSFORM_KEYS
from abn_torchrl.schemas import GROUP_SCHEMAS, ClutterSchema, EnvSchema, RewardsSchema, TrainConfig, checked

APPS = {  # app module -> (config name, overrides it needs to compose)
    "abn_torchrl.train_dqn": ("train_dqn", []),
    "abn_torchrl.distill": ("distill", ["dqn_checkpoint=x"]),
    "abn_torchrl.explain.__main__": ("explain", []),
    "abn_torchrl.evaluate": ("evaluate", ["checkpoint=x"]),
    "abn_torchrl.train_segnet": ("train_segnet", []),
    "abn_torchrl.real_demo": ("real_demo", []),
    "abn_torchrl.pipeline": ("pipeline", []),
}


def composed(app: str, overrides: list[str]):
    name, needed = APPS[app]
    return compose_app(name, [*needed, *overrides])


@pytest.mark.parametrize("app", APPS)
def test_every_apps_default_config_passes_its_groups_schemas(app):
    cfg = composed(app, [])
    groups = [group for group in GROUP_SCHEMAS if group in cfg]
    assert "seeds" in groups
    for group in groups:
        assert OmegaConf.get_type(cfg[group]) is GROUP_SCHEMAS[group]  # typed by Hydra at composition
        assert isinstance(checked(GROUP_SCHEMAS[group], cfg[group], group), GROUP_SCHEMAS[group])


@pytest.mark.parametrize("preset", ["quick", "paper", "clutter", "memory_margin"])
@pytest.mark.parametrize("app", ["abn_torchrl.train_dqn", "abn_torchrl.distill", "abn_torchrl.explain.__main__",
                                 "abn_torchrl.pipeline"])  # the apps with a preset group  # fmt: skip
def test_every_app_takes_the_presets(app, preset):
    cfg = composed(app, [f"preset={preset}"])
    check_config(cfg, lambda _: None)  # a preset's keys of a group the app does not compose are not its config


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("train.lr=abc", "train.lr"),
        ("train.max_minutes=soon", "train.max_minutes"),
        ("explain.sanity.epochs=many", "explain.sanity.epochs"),
        ("segnet.augment.flip=maybe", "segnet.augment.flip"),
        ("seeds.train=first", "seeds.train"),
        ("train.lrr=0.1", "train.lrr"),  # a typo is an unknown key, not a new one
        ("env.image_size=big", "env.image_size"),
        ("env.clutter.max_count=many", "env.clutter.max_count"),
        ("env.rewards.gaol=30", "env.rewards.gaol"),
        ("env.camera_fov=90", "env.camera_fov"),
    ],
)
def test_a_wrong_type_or_an_unknown_key_stops_composition_naming_the_key(override, key):
    with pytest.raises(ConfigCompositionException) as caught:
        composed("abn_torchrl.pipeline", [override])
    assert key in f"{caught.value} {caught.value.__cause__}"


def test_a_plain_config_is_checked_as_a_composed_one():
    train = OmegaConf.to_container(composed("abn_torchrl.train_dqn", []).train, resolve=True)
    assert checked(TrainConfig, train, "train").lr == train["lr"]
    with pytest.raises(ConfigError, match=r"^train\.gamma must be in \(0, 1\)"):
        checked(TrainConfig, train | {"gamma": 1.0}, "train")
    with pytest.raises(ConfigError, match=r"^train\.frames: Value 'many'"):
        checked(TrainConfig, train | {"frames": "many"}, "train")
    with pytest.raises(ConfigError, match=r"^train\.eps_frames: .*missing"):
        checked(TrainConfig, {k: v for k, v in train.items() if k != "eps_frames"}, "train")


def test_the_env_schema_is_the_mutable_twin_of_the_env_dataclasses():
    def types(cls, skip=()):
        hints = typing.get_type_hints(cls)
        as_list = {tuple[str, ...]: list[str], Rewards: RewardsSchema, ClutterConfig: ClutterSchema}
        names = [f.name for f in dataclasses.fields(cls) if f.name not in skip]
        return {name: as_list.get(hints[name], hints[name]) for name in names}

    env = types(EnvSchema)
    assert {k: v for k, v in env.items() if k not in TRANSFORM_KEYS} == types(HomeNavConfig, skip=("sensors",))
    assert set(TRANSFORM_KEYS) <= env.keys()
    assert types(RewardsSchema) == types(Rewards) and types(ClutterSchema) == types(ClutterConfig)


def test_env_overrides_compose_and_bad_env_values_name_the_key():
    cfg = composed("abn_torchrl.train_dqn", ["env.image_size=32", "env.clutter.max_count=2", "env.previous_action=4",
                                             "env.layout=[procedural,living_room]"])  # fmt: skip
    check_config(cfg, lambda _: None)
    assert cfg.env.image_size == 32 and cfg.env.previous_action == 4
    for override, message in [("env.frame_stack=0", r"^env\.frame_stack must be"),
                              ("env.layout=[no_such_home]", r"^env\.layout: .*no_such_home"),
                              ("env.input=thermal", r"^env\.input: unknown input type")]:  # fmt: skip
        with pytest.raises(ConfigError, match=message):
            check_config(composed("abn_torchrl.train_dqn", [override]), lambda _: None)


@pytest.mark.parametrize(
    ("app", "override", "message"),
    [
        ("abn_torchrl.train_dqn", "train.gamma=1.5", r"train\.gamma must be in \(0, 1\)"),
        ("abn_torchrl.distill", "distill.milestones=[75,50]", r"distill\.milestones must be increasing"),
        ("abn_torchrl.explain.__main__", "explain.states=1", r"explain\.states must be at least 2"),
        ("abn_torchrl.evaluate", "homes.seen=[]", r"homes\.seen must be a non-empty list"),
        ("abn_torchrl.train_segnet", "segnet.augment.flip=2", r"segnet\.augment\.flip is a probability"),
        ("abn_torchrl.real_demo", "homes.unseen=[no_such_home]", r"homes\.unseen: .*no_such_home"),
        ("abn_torchrl.pipeline", "model.hidden=0", r"model\.hidden must be a positive integer"),
    ],
)
def test_every_app_refuses_a_bad_value_in_one_line_before_any_work(app, override, message, tmp_path, monkeypatch):
    _, needed = APPS[app]
    monkeypatch.setattr(sys, "argv", [app, *needed, override, f"hydra.run.dir={tmp_path / 'run'}"])
    with pytest.raises(SystemExit) as stopped:
        importlib.import_module(app).main()
    text = str(stopped.value.code)
    assert text.startswith("config error: ") and "\n" not in text
    assert re.search(message, text), text
    written = {path.name for path in (tmp_path / "run").iterdir()}
    assert written <= {".hydra", f"{app.split('.')[1]}.log", "explain.log"}  # Hydra's own files, no results
