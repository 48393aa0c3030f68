"""One strategy object per strategy: an override that contradicts it is refused naming both keys,
before anything is written, and the run's name derives from it."""

import pytest
from _pipeline import CONF, EXPERIMENTS, cli, compose_cfg, files_in
from omegaconf import OmegaConf

from cppomdp_rl.config.strategies import STRATEGIES, strategy_of


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_every_experiment_is_its_strategy(experiment):
    cfg = compose_cfg(f"+experiment={experiment}", "budget=smoke")
    s = strategy_of(cfg)
    assert s.run_name(cfg.env.task) == cfg.experiment == experiment
    assert (cfg.env.channel, cfg.strategy.learn_sensors) == (s.channel, s.learn_sensors)


@pytest.mark.parametrize("overrides,keys", [
    (("+experiment=cjcc_muling", "env.channel=distributed"), ("env.channel", "strategy.name='cjcc'")),
    (("+experiment=oc_muling", "strategy.channel=centralized"), ("strategy.channel='centralized'", "strategy.name='oc'")),
    (("+experiment=cc_debris", "strategy.sender=random"), ("strategy.sender='random'", "strategy.name='cc'")),
    (("+experiment=rc_debris", "strategy.learn_sensors=true"), ("strategy.learn_sensors", "strategy.name='rc'")),
])
def test_a_contradicting_override_names_both_keys(overrides, keys):
    with pytest.raises(ValueError) as err:
        compose_cfg(*overrides, "budget=smoke")
    for k in keys:
        assert k in str(err.value), str(err.value)


def test_a_strategy_is_written_once_and_its_name_carries_its_facts():
    # conf/strategy/ names a strategy; its channel, learning groups and default sender come from
    # config/strategies.py, so renaming it on the command line carries all of them along.
    for name in STRATEGIES:
        file = OmegaConf.to_container(OmegaConf.load(CONF / "strategy" / f"{name}.yaml"))
        assert file.get("strategy", file) == {"name": name}  # (djcc's, a global-package file, also tunes its learner)
    cfg = compose_cfg("+experiment=oc_muling", "strategy.name=djcc", "budget=smoke")
    assert (cfg.experiment, cfg.env.channel, cfg.strategy.learn_sensors, cfg.strategy.sender) == (
        "djcc_muling", "distributed", True, "aloha")


def test_a_config_built_in_code_with_another_name_is_refused():
    from dataclasses import replace

    from cppomdp_rl.config import validate

    cfg = compose_cfg("+experiment=cjcc_debris", "budget=smoke")
    with pytest.raises(ValueError, match="experiment='cc_debris' contradicts strategy.name='cjcc'"):
        validate(replace(cfg, experiment="cc_debris"))


def test_a_free_choice_within_the_strategy_is_kept():
    cfg = compose_cfg("+experiment=djcc_debris", "budget=smoke", "strategy.sender=closest")
    assert cfg.strategy.sender == "closest" and cfg.experiment == "djcc_debris"
    assert set(STRATEGIES) == {"cjcc", "djcc", "cc", "rc", "oc", "nc"}


@pytest.mark.e2e
def test_the_cli_refuses_a_mislabelled_run_and_writes_nothing(tmp_path):
    run_dir = tmp_path / "run"
    p = cli("+experiment=cjcc_muling", "env.channel=distributed", "budget=smoke", "progress=false",
            f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode != 0 and "contradicts strategy.name='cjcc'" in p.stderr + p.stdout
    assert not run_dir.exists() and files_in(tmp_path) == []
