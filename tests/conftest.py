"""Shared fixtures: composing the Hydra configs of the apps as a user would."""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_dir

from abn_torchrl.config import CONF_DIR


@pytest.fixture
def compose_config():
    """``compose_config("train_dqn", ["train.frames=300", ...])`` -> the composed DictConfig."""

    def _compose(name: str, overrides: list[str]):
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(config_name=name, overrides=overrides)

    return _compose
