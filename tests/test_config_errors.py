"""Bad configs fail at start with a message naming the key and write nothing; the evaluate and
report command lines work on finished runs."""

from __future__ import annotations

import csv
import json

import pytest
from _pipeline import cli, compose_cfg, files_in, smoke_cfg, tree_digest

from cppomdp_rl.training.run import run_experiment

BASE = ("+experiment=djcc_muling", "budget=smoke", "progress=false")


# ----------------------------------------------------------------------------- composition order
def test_budget_overrides_learner_defaults_and_the_command_line_overrides_both():
    smoke = smoke_cfg("djcc_muling")
    for group in (smoke.robot, smoke.sensors):  # conf/learner/tuned/smoke.yaml, not conf/learner/dqn.yaml
        assert (group.batch_size, group.updates_per_batch, group.warmup, group.buffer_size) == (32, 1, 64, 4096)
    paper = compose_cfg("+experiment=cjcc_debris", "budget=paper")
    assert (paper.robot.updates_per_batch, paper.robot.width) == (32, 32)  # conf/learner/tuned/paper_robot.yaml
    assert paper.robot.lr == paper.sensors.lr == 1e-3  # the learner's default: paper.yaml leaves it
    assert (paper.budget.robot_episodes, paper.budget.sensor_episodes, paper.budget.n_test) == (100_000, 500_000, 10_000)
    cli_wins = compose_cfg("+experiment=cjcc_debris", "budget=paper", "robot.lr=0.01", "env.K_p=3")
    assert cli_wins.robot.lr == 0.01 and cli_wins.sensors.lr == 1e-3 and cli_wins.env.K_p == 3
    assert cli_wins.experiment == "cjcc_debris" and cli_wins.env.task == "debris"


# ----------------------------------------------------------------------------- misspelt keys
@pytest.mark.e2e
@pytest.mark.parametrize("override,key", [("env.KP=3", "KP"), ("budget.robot_episode=5", "robot_episode")])
def test_misspelt_key_fails_in_hydra_and_writes_nothing(override, key, tmp_path):
    run_dir = tmp_path / "run"
    p = cli(*BASE, override, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode == 2  # Hydra's refusals exit as the project's own do
    err = p.stderr + p.stdout
    assert err.startswith("error: ") and "HYDRA_FULL_ERROR" not in err and "To append" not in err, err[-2000:]
    assert f"Could not override '{override.split('=')[0]}'" in err and f"Key '{key}' not in" in err, err[-2000:]
    assert not run_dir.exists(), "a run directory was created for a config that cannot run"
    assert files_in(tmp_path) == []


@pytest.mark.e2e
@pytest.mark.parametrize("override,key", [("+env.KP=3", "env.KP"), ("+budget.robot_episode=5", "budget.robot_episode"),
                                          ("+colour=red", "colour"), ("+env.link.pp=0.1", "env.link.pp")])
def test_a_key_added_with_plus_is_refused_naming_it_and_writes_nothing(override, key, tmp_path):
    """Hydra's own hint for a misspelt key is to add it with '+', which a structured config takes:
    the schema then refuses it, exit 2, before anything is written."""
    run_dir = tmp_path / "run"
    p = cli(*BASE, override, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode == 2, p.stderr[-2000:]
    assert f"error: {key} is not a config key" in p.stderr, p.stderr[-2000:]
    assert not run_dir.exists() and files_in(tmp_path) == []


@pytest.mark.e2e
@pytest.mark.parametrize("module", ["cppomdp_rl.cli.evaluate", "cppomdp_rl.cli.render"])
def test_the_evaluate_and_render_clis_refuse_a_plus_key_too(module, tmp_path):
    p = cli("robot=oracle", "sender=closest", "+env.KP=3", cwd=tmp_path, module=module)
    assert p.returncode == 2 and "error: env.KP is not a config key" in p.stderr, p.stderr[-2000:]
    assert files_in(tmp_path) == []


@pytest.mark.parametrize("override", ["env.K_p=abc", "budget.n_rounds=two", "progress=maybe"])
def test_wrongly_typed_value_is_rejected_by_the_schema(override):
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    with pytest.raises((HydraException, OmegaConfBaseException), match=override.split("=")[0].split(".")[-1]):
        compose_cfg(*BASE, override)


# ----------------------------------------------------------------------------- out-of-range values
@pytest.mark.e2e
@pytest.mark.parametrize("override", ["env.K_p=0", "env.eta=-1", "budget.n_test=0", "robot.lr=-1", "strategy.sender=foo"])
def test_out_of_range_value_exits_2_naming_the_key(override, tmp_path):
    key, value = override.split("=")
    run_dir = tmp_path / "run"
    p = cli(*BASE, override, f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    assert f"error: {key}=" in p.stderr and "is invalid" in p.stderr, p.stderr[-2000:]
    assert "Traceback" not in p.stderr
    assert files_in(run_dir) == [], "a rejected config left files in its run directory"
    assert files_in(tmp_path) == []
    assert not run_dir.exists(), "a rejected config left Hydra's empty run directory behind"


@pytest.mark.parametrize("override,key", [
    ("sensors.gamma=1.5", "sensors.gamma"), ("budget.num_envs=0", "budget.num_envs"),
    ("budget.sensor_episodes=-1", "budget.sensor_episodes"), ("env.N=7", "env.N"),
    ("budget.final_robot_episodes=-1", "budget.final_robot_episodes"),
    ("strategy.aloha_p=2", "strategy.aloha_p"), ("strategy.name=xx", "strategy.name"), ("device=tpu", "device"),
    ("robot.eps_end=0.95", "robot.eps_init"), ("robot.buffer_size=8", "robot.buffer_size"),
    ("env.channel=oracle", "env.channel"),  # DJCC's strategy binds its channel (cppomdp_rl/config/strategies.py)
    ("sensors.network=ego", "sensors.network"), ("robot.width=0", "robot.width"),
    ("sensors.n_steps=2", "sensors.n_steps"), ("robot.n_steps=0", "robot.n_steps"),
    ("budget.planner_n_test=-1", "budget.planner_n_test"),
    ("budget.sensor_num_envs=-2", "budget.sensor_num_envs"), ("budget.sensor_frames_per_env=-1", "budget.sensor_frames_per_env"),
    ("sensors.explore_probs=[0.5,0.25,0.25]", "sensors.explore_probs"),
    ("robot.explore_probs=[0.5,0.6]", "robot.explore_probs"),
])
def test_validate_names_the_key(override, key):
    with pytest.raises(ValueError, match=rf"^{key}="):
        compose_cfg(*BASE, override)


def test_validation_happens_before_anything_is_written(tmp_path):
    cfg = smoke_cfg("djcc_muling")
    cfg.env.K_p = 0  # the dataclass was validated before the change: run_experiment must check again
    with pytest.raises(ValueError, match="env.K_p"):
        run_experiment(cfg, tmp_path / "run")
    assert files_in(tmp_path) == []


@pytest.mark.e2e
def test_resume_without_config_fails_clearly(tmp_path):
    target = tmp_path / "not_a_run"
    target.mkdir()
    (target / "notes.txt").write_text("keep me")
    scratch = tmp_path / "scratch"
    p = cli(f"resume={target}", f"hydra.run.dir={scratch}", cwd=tmp_path)
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    assert f"error: resume='{target}' is invalid: no config.yaml in that directory" in p.stderr, p.stderr[-2000:]
    assert files_in(target) == ["notes.txt"] and files_in(scratch) == [] and not scratch.exists()


# ----------------------------------------------------------------------------- evaluate and report CLIs
@pytest.mark.e2e
def test_evaluate_cli_on_a_finished_run_reproduces_its_evaluation(tmp_path, smoke_run):
    run_dir, result = smoke_run("cjcc_muling")
    before = tree_digest(run_dir)
    b = result["config"]["budget"]
    out = tmp_path / "eval.json"
    # The run's own evaluation seed and grid count: the reloaded policies must give the same figures.
    p = cli(f"run_dir={run_dir}", f"n_test={b['n_test']}", f"num_envs={b['eval_envs']}", "seed=1000003", f"out={out}",
            cwd=tmp_path, module="cppomdp_rl.cli.evaluate")
    assert p.returncode == 0, p.stderr[-2000:]
    assert f"cjcc_muling (learned): {b['n_test']} episodes" in p.stdout
    ev = result["evaluation"]
    assert (f"N_step mean {ev['n_step_mean']:.2f}  p5 {ev['n_step_p5']:.0f}  p25 {ev['n_step_p25']:.0f}  "
            f"median {ev['n_step_p50']:.0f}  p75 {ev['n_step_p75']:.0f}  p95 {ev['n_step_p95']:.0f}") in p.stdout
    assert json.loads(out.read_text()) == ev
    assert tree_digest(run_dir) == before, "evaluate modified the run directory"
    assert files_in(tmp_path) == ["eval.json"]


@pytest.mark.e2e
def test_report_cli_finds_the_swept_key(tmp_path):
    root = tmp_path / "sweep"
    for i, k_p in enumerate((3, 5)):
        run_experiment(smoke_cfg("oc_muling", f"env.K_p={k_p}", "figures=false"), root / str(i))
    p = cli(str(root), cwd=tmp_path, module="cppomdp_rl.cli.report")
    assert p.returncode == 0, p.stderr[-2000:]
    assert "2 runs, swept: env.K_p" in p.stdout
    with open(root / "report.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    assert sorted(int(r["env.K_p"]) for r in rows) == [3, 5]
    config_columns = {c for c in rows[0] if "." in c}
    assert config_columns == {"env.K_p"}, config_columns  # only the swept key, not every config key
    for r in rows:
        res = json.loads((root / r["run_dir"].split("/")[-1] / "results.json").read_text())
        assert float(r["n_step_p50"]) == res["evaluation"]["n_step_p50"]
    assert (root / "report.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.e2e
def test_report_cli_without_runs_exits_2(tmp_path):
    p = cli(str(tmp_path), cwd=tmp_path, module="cppomdp_rl.cli.report")
    assert p.returncode == 2 and "no results.json under" in p.stderr
    assert files_in(tmp_path) == []


# ----------------------------------------------------------------------------- output paths
def run_copy(smoke_run, tmp_path):
    import shutil

    run_dir, _ = smoke_run("cjcc_muling")
    copy = tmp_path / "run"
    shutil.copytree(run_dir, copy)
    return copy


@pytest.mark.e2e
@pytest.mark.parametrize("target", ["results.json", "config.yaml", "figures/new.json"])
def test_evaluate_refuses_an_out_inside_a_run_folder_and_changes_nothing(smoke_run, tmp_path, target):
    run = run_copy(smoke_run, tmp_path)
    before = tree_digest(run)
    p = cli(f"run_dir={run}", f"out={run / target}", "n_test=4", "overwrite=true", cwd=tmp_path,
            module="cppomdp_rl.cli.evaluate")
    assert p.returncode == 2 and "lies inside the run folder" in p.stderr and "out=" in p.stderr, p.stderr[-2000:]
    assert tree_digest(run) == before


@pytest.mark.e2e
@pytest.mark.parametrize("module, out", [("cppomdp_rl.cli.evaluate", "e.json"), ("cppomdp_rl.cli.render", "x.gif")])
def test_outputs_need_an_existing_folder_and_overwrite_for_an_existing_file(tmp_path, module, out):
    base = ("robot=oracle", "sender=closest") + (("n_test=4",) if module.endswith("evaluate") else ())
    p = cli(*base, f"out={tmp_path / 'missing' / out}", cwd=tmp_path, module=module)
    assert p.returncode == 2 and "does not exist" in p.stderr, p.stderr[-2000:]
    assert not (tmp_path / "missing").exists()  # refused before any work: no folder made
    written = tmp_path / (out if module.endswith("evaluate") else "x_0.gif")
    written.write_text("earlier work")
    p = cli(*base, f"out={tmp_path / out}", cwd=tmp_path, module=module)
    assert p.returncode == 2 and "overwrite=true" in p.stderr, p.stderr[-2000:]
    assert written.read_text() == "earlier work"
    p = cli(*base, f"out={tmp_path / out}", "overwrite=true", cwd=tmp_path, module=module)
    assert p.returncode == 0, p.stderr[-2000:]
    assert written.read_bytes() != b"earlier work"


def test_evaluate_names_the_key_it_was_given():
    from cppomdp_rl.cli.evaluate import EvaluateConfig, run

    with pytest.raises(ValueError, match=r"run_dir='outputs/nope' is invalid"):
        run(EvaluateConfig(run_dir="outputs/nope"))
    with pytest.raises(ValueError, match=r"^n_test=0 is invalid"):
        run(EvaluateConfig(n_test=0))


@pytest.mark.e2e
@pytest.mark.parametrize("args", [("budget=nope",), ("env.K_p=abc",), ("+experiment=cc_debris",)])
def test_every_refused_config_exits_2_with_one_message_style(args, tmp_path):
    """An unknown group option, a wrongly typed value, a group chosen twice: Hydra's own refusals,
    in the project's format (exit 2, `error: ...`, no traceback)."""
    p = cli(*BASE, *args, cwd=tmp_path)
    assert p.returncode == 2 and p.stderr.startswith("error: ") and "Traceback" not in p.stderr, p.stderr[-2000:]
    assert files_in(tmp_path) == []


def test_a_crash_keeps_its_traceback_and_another_exit_code(monkeypatch):
    """hydra_entry turns only config refusals into exit 2; anything else propagates (Python: exit 1
    with the traceback), and a user's HYDRA_FULL_ERROR=1 keeps the config errors' traceback too."""
    from hydra.errors import ConfigCompositionException

    from cppomdp_rl.cli.common import hydra_entry

    def crash():
        raise RuntimeError("a bug")

    def refused():
        raise ConfigCompositionException("Could not find 'budget/nope'")

    monkeypatch.delenv("HYDRA_FULL_ERROR", raising=False)
    with pytest.raises(RuntimeError, match="a bug"):
        hydra_entry(crash)
    with pytest.raises(SystemExit) as e:
        hydra_entry(refused)
    assert e.value.code == 2
    monkeypatch.setenv("HYDRA_FULL_ERROR", "1")
    with pytest.raises(ConfigCompositionException):
        hydra_entry(refused)
