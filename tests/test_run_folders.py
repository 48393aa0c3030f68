"""One run, one folder: runs started in the same second get folders of their own, a run refuses a
folder that holds another run's files (only resume= writes there), and a run that writes nothing
leaves no empty folders behind.

Before: three runs launched together shared outputs/<experiment>/<second>/ (config.yaml of one
seed, results.json of another, three TensorBoard event files mixed), and every rejected run or
resume left an empty outputs/<experiment>/.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import subprocess

import pytest
from _pipeline import CONF, PYTHON, cli, cli_env, files_in, smoke_cfg, tree_digest
from omegaconf import OmegaConf

from cppomdp_rl.training.run import run_experiment

pytestmark = pytest.mark.e2e

QUICK = ("+experiment=oc_debris", "budget=smoke", "progress=false", "threads=1", "budget.robot_episodes=8")


def test_three_runs_started_together_get_three_complete_consistent_folders(tmp_path):
    procs = {s: subprocess.Popen([PYTHON, "-m", "cppomdp_rl", *QUICK, f"seed={s}"], cwd=tmp_path, env=cli_env(),
                                 text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE) for s in (1, 2, 3)}
    printed = {}
    for s, p in procs.items():
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-3000:]
        printed[s] = next(line.split()[-1] for line in out.splitlines() if line.startswith("results:"))
    folders = sorted((tmp_path / "outputs" / "oc_debris").iterdir())
    assert len(folders) == 3, folders
    assert len(set(printed.values())) == 3, printed
    for s, path in printed.items():
        run_dir = (tmp_path / path).parent
        assert OmegaConf.load(run_dir / "config.yaml").seed == s
        assert json.loads((run_dir / "results.json").read_text())["seed"] == s
        events = [f for f in files_in(run_dir / "tensorboard") if "/" not in f]
        assert len(events) == 1, events  # this run's event file only


def hydra_run_dir() -> str:
    from hydra import compose, initialize_config_dir

    from cppomdp_rl.studies.config import register_configs

    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=["+experiment=oc_debris"], return_hydra_config=True)
        return str(cfg.hydra.run.dir)


def test_the_default_folder_is_unique_within_one_second():
    dirs = [hydra_run_dir() for _ in range(3)]
    stamps = {d.rsplit("_", 1)[0] for d in dirs}
    if len(stamps) > 1:  # the clock ticked between two composes: try once more
        dirs = [hydra_run_dir() for _ in range(3)]
    assert len(set(dirs)) == 3, dirs
    assert all(d.startswith("outputs/oc_debris/") for d in dirs)


def test_a_fresh_run_refuses_a_folder_holding_another_runs_files(tmp_path, smoke_run):
    ref_dir, _ = smoke_run("oc_muling")
    run_dir = tmp_path / "run"
    shutil.copytree(ref_dir, run_dir)
    before = tree_digest(run_dir)
    with pytest.raises(ValueError, match="already holds checkpoints, config.yaml, .*resume="):
        run_experiment(smoke_cfg("oc_muling", "seed=4"), run_dir)
    assert tree_digest(run_dir) == before

    p = cli("+experiment=oc_muling", "budget=smoke", "progress=false", f"hydra.run.dir={run_dir}", cwd=tmp_path)
    assert p.returncode == 2 and f"error: run directory '{run_dir}' already holds" in p.stderr, p.stderr[-2000:]
    assert tree_digest(run_dir) == before


def test_a_folder_in_use_by_another_process_is_refused(tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    fd = os.open(run_dir, os.O_RDONLY)  # what a running run holds
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(ValueError, match="is in use by another running process"):
            run_experiment(smoke_cfg("oc_muling"), run_dir)
    finally:
        os.close(fd)
    assert files_in(run_dir) == []


def test_a_rejected_run_leaves_no_empty_folders(tmp_path):
    p = cli(*QUICK, "env.K_p=0", cwd=tmp_path)  # the default hydra.run.dir: outputs/oc_debris/<time>
    assert p.returncode == 2 and "error: env.K_p=0" in p.stderr, p.stderr[-2000:]
    assert list(tmp_path.iterdir()) == []


def test_a_resume_leaves_no_empty_folders(tmp_path, smoke_run):
    ref_dir, ref = smoke_run("oc_muling")
    run_dir = tmp_path / "run"
    shutil.copytree(ref_dir, run_dir)  # a finished run: the resume says so and changes no file
    before = tree_digest(run_dir)
    p = cli(f"resume={run_dir}", "progress=false", "threads=1", cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "is a finished run" in p.stdout and "no file changed" in p.stdout, p.stdout[-2000:]
    assert list(tmp_path.iterdir()) == [run_dir]
    assert tree_digest(run_dir) == before  # no second TensorBoard file, the same results.json
    assert json.loads((run_dir / "results.json").read_text())["evaluation"] == ref["evaluation"]
