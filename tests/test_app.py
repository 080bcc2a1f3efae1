"""run_app: a bad config found by validate or by the work itself ends the app with one line, no traceback."""

from __future__ import annotations

import pytest
from hydra.core.hydra_config import HydraConfig

from abn_torchrl.app import run_app
from abn_torchrl.config import ConfigError, compose_app


def fail(_cfg, *_):
    raise ConfigError("real_proxy.env.appearance must be a held-out appearance, not 'sim'")


@pytest.mark.parametrize("where", ["validate", "work"])
def test_a_config_error_is_one_line_wherever_it_is_found(where, tmp_path):
    cfg = compose_app("real_demo", [f"hydra.runtime.output_dir={tmp_path}"], return_hydra_config=True)
    HydraConfig.instance().set_config(cfg)
    validate, work = (fail, lambda *_: None) if where == "validate" else (lambda _: None, fail)
    with pytest.raises(SystemExit, match=r"^config error: real_proxy\.env\.appearance must be a held-out"):
        run_app(cfg, validate, work)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("seeds.distill=1500000", r"seeds\.distill \(1500000\) must be above seeds\.navigation \(2000000\)"),
        ("seeds.train=-1", r"seeds\.train must be a non-negative integer"),
    ],
)
def test_overlapping_stage_seeds_are_refused_before_any_work(override, message, tmp_path):
    cfg = compose_app("real_demo", [f"hydra.runtime.output_dir={tmp_path}", override], return_hydra_config=True)
    HydraConfig.instance().set_config(cfg)
    started = []
    with pytest.raises(SystemExit, match=f"^config error: {message}"):
        run_app(cfg, started.append, lambda *_: started.append("work"))
    assert not started  # neither validate nor the work ran


def test_every_app_takes_its_seeds_from_the_one_seeds_group():
    shifted = {app: compose_app(app, ["seeds.navigation=2500000", *extra])
               for app, extra in [("evaluate", ["checkpoint=x"]), ("real_demo", []), ("pipeline", [])]}  # fmt: skip
    assert shifted["evaluate"].seed == shifted["real_demo"].seed == shifted["pipeline"].evaluate.seed == 2500000
