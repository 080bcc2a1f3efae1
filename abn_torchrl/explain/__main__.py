"""``python -m abn_torchrl.explain [runs=...]``: the explanation-quality study of (DQN, attention branch) pairs.

How faithful each saliency method is to the frozen DQN's decisions on held-out states: deletion and
insertion AUCs with episode-bootstrap intervals, paired tests against the attention map, per-run spread,
and the model-randomisation sanity check (:mod:`abn_torchrl.explain.quality`) -> ``explain.json``,
``auc.md``, curve plots and map grids in the run folder.
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig

from abn_torchrl.agents import checked_load
from abn_torchrl.app import run_app
from abn_torchrl.checkpoint import load_checkpoint
from abn_torchrl.config import CONF_DIR, ConfigError, require_positive_int
from abn_torchrl.explain.quality import REFERENCE, ExplainJob, explain


def validate(cfg: DictConfig) -> None:
    require_positive_int(cfg.torch_threads, "torch_threads")
    if not cfg.runs:
        raise ConfigError("runs must name at least one (dqn, branch) checkpoint pair")
    inputs = {}
    for name, run in cfg.runs.items():
        for key, kind in (("dqn", "dqn"), ("branch", "attention_branch")):
            if run.get(key) is None:
                raise ConfigError(f"runs.{name}.{key} is missing")
            state = checked_load(f"runs.{name}.{key}", load_checkpoint, run[key], kind)
            if kind == "dqn":
                inputs[name] = (state["config"]["env"]["input"], state["config"]["env"]["image_size"])
                if state["config"].get("model", {}).get("recurrent_hidden"):
                    raise ConfigError(f"runs.{name}.dqn: {run.dqn} is a recurrent DQN; the attention branch and the "
                                      "explanation scores read one-frame networks")  # fmt: skip
    if len(set(inputs.values())) > 1:
        raise ConfigError(f"runs must share one input type and image size to be pooled, got {inputs}")


@hydra.main(config_path=str(CONF_DIR), config_name="explain", version_base="1.3")
def main(cfg: DictConfig) -> None:
    result, run_dir = run_app(cfg, validate, lambda cfg, run_dir: explain(ExplainJob.from_config(cfg), run_dir))
    ours = result["auc"][REFERENCE]
    print(
        f"attention AUC (DQN probability): deletion {ours['deletion']['dqn_probability']['mean']:.3f}, "
        f"insertion {ours['insertion']['dqn_probability']['mean']:.3f}; results in {run_dir}"
    )


if __name__ == "__main__":
    main()
