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


def test_budgets_set_no_learner_keys_and_presets_repeat_no_default():
    """A budget holds the experiment's budget; the learner settings
    it needs are presets in conf/learner/tuned/, chosen in its defaults list, each value a change from
    DQNConfig's default (a preset that repeated a default would hide a later change of it)."""
    from dataclasses import fields

    from cppomdp_rl.learners.dqn import DQNConfig

    default = {f.name: f.default for f in fields(DQNConfig)}
    presets = {p.stem for p in (CONF / "learner" / "tuned").glob("*.yaml")}
    used = set()
    for path in sorted((CONF / "budget").glob("*.yaml")):
        cfg = OmegaConf.load(path)
        assert not {"robot", "sensors"} & set(cfg), f"{path.name} sets learner keys: move them to conf/learner/tuned/"
        # (and how it computes: compile, precision, which change no learner setting)
        # (no env key: the reward is conf/reward/'s choice, the same whatever the budget)
        assert set(cfg) - {"defaults"} <= {"budget", "compile", "precision"}, f"{path.name} sets {sorted(set(cfg))}"
        chosen = {str(k): v for entry in cfg.defaults if not isinstance(entry, str) for k, v in entry.items()}
        extends = [e for e in cfg.defaults if isinstance(e, str) and e != "_self_"]
        if extends:  # another budget's file, learner presets included (paper_fast: paper on the fast path)
            assert not chosen and all((CONF / "budget" / f"{e}.yaml").is_file() for e in extends), path.name
            continue
        assert set(chosen) == {"/learner/tuned@robot", "/learner/tuned@sensors"}, path.name
        used |= set(chosen.values())
    assert used == presets  # no preset is left unused
    for name in sorted(presets):
        cfg = OmegaConf.to_container(OmegaConf.load(CONF / "learner" / "tuned" / f"{name}.yaml"))
        for key, value in cfg.items():
            assert key in default, f"learner/tuned/{name}.yaml: {key} is not a DQNConfig key"
            assert value != default[key], f"learner/tuned/{name}.yaml repeats DQNConfig's default {key}={value!r}"


def test_the_reward_is_its_own_choice_whatever_the_budget():
    from _pipeline import compose_cfg

    budgets = sorted(p.stem for p in (CONF / "budget").glob("*.yaml"))
    shaped = {b: compose_cfg("+experiment=cc_muling", f"budget={b}").env.retreat_penalty for b in budgets}
    assert shaped == {b: True for b in budgets}  # the default, conf/reward/retreat_penalty.yaml
    paper = {b: compose_cfg("+experiment=cc_muling", f"budget={b}", "reward=paper").env.retreat_penalty for b in budgets}
    assert paper == {b: False for b in budgets}
