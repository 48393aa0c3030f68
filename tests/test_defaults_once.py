"""Defaults are written once, in the schema's dataclasses: the yaml files that only select a
schema section (conf/learner/) hold no values, and conf/config.yaml sets only what ties the groups
together (interpolations), so a changed default cannot disagree with a copy of it."""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

CONF = Path(__file__).resolve().parent.parent / "conf"


def test_learner_files_hold_no_values():
    for path in sorted((CONF / "learner").glob("*.yaml")):
        cfg = OmegaConf.load(path)
        assert cfg is None or len(cfg) == 0, f"{path.name} repeats DQNConfig's defaults: {list(cfg)}"


def test_the_primary_config_sets_only_interpolations():
    cfg = OmegaConf.load(CONF / "config.yaml")
    values = {k: v for k, v in OmegaConf.to_container(cfg).items() if k not in ("defaults", "hydra")}
    flat = [(f"{k}.{kk}", vv) for k, v in values.items() for kk, vv in (v.items() if isinstance(v, dict) else [("", v)])]
    assert flat, "expected the run name and the channel binding"
    for key, value in flat:
        assert isinstance(value, str) and value.startswith("${"), f"conf/config.yaml sets {key}={value!r}: a default"
