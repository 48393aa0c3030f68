"""Studies: a set of runs as one Hydra multirun, kept and reported in one place.

    python -m cppomdp_rl -m +study=kp_eta [hydra/launcher=local_parallel]

A study is `conf/study/<name>.yaml`: it sets `study.name`, the budget, the sweep
(`hydra.sweeper.params`) and each run's folder name `study.run`; what all training studies share
(run folders, this module's callback, one thread per run) it takes from conf/study_base/training.yaml.
A study of unrelated runs sweeps over its variant files, `conf/study/<name>/<run>.yaml`, one
experiment and its overrides each.

Each run trains in `<study.runs_dir>/<name>/<run>/` (checkpoints with replay buffers, TensorBoard:
not for the repository). When the sweep ends, `StudyCallback` keeps every finished run's small
artefacts in `<study.results_dir>/<name>/<run>/` (with its greedy policies unless the study sets
`study.keep_policies: false`, and its training curves unless `study.keep_curves: false`,
docs/results_policy.md) and writes the study's report there and its
page, `<study.page>/<name>.md` (cppomdp_rl/studies/report.py), then calls the study's own summary, if it
names one (`study.summary`: the reproduction's table and figures, cppomdp_rl/studies/reproduction.py), and
adds an entry to its PROVENANCE.md: when, the command, the commit, the machine, the runs it kept.

Re-running a study trains only what is missing: a run already kept, or finished in its training
folder, is skipped when its recorded config agrees with the study's on every key it records (a
key added to the schema later takes a default that keeps the old behaviour); one that disagrees is
an error naming the key, and nothing is overwritten. A run stopped after a checkpoint resumes; one
stopped before its first checkpoint is set aside and started afresh.
"""

from __future__ import annotations

import json
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Optional

from ..config import CONF_DIR
from ..machine import cpu_name
from .compare import differences, disagreement
from .config import StudyRunConfig, summary_function

KEPT_FILES = ("config.yaml", "results.json", "n_step_test.npy", "training_curves.npz", "belief_planner.json",
              "q_gap.json")


def kept_dir(cfg: StudyRunConfig) -> Path:
    return Path(cfg.study.results_dir) / cfg.study.name / cfg.study.run


def stopped_dir(cfg: StudyRunConfig) -> Path:
    return Path(cfg.study.stopped_dir) / cfg.study.name / cfg.study.run


def plan(cfg: StudyRunConfig, run_dir: Path) -> tuple[str, Any]:
    """What a study's job does in `run_dir`: ("done", results) when the run is finished (kept or
    in its training folder), ("resume", run_dir) after a checkpoint, else ("fresh", run_dir).
    A ValueError, before anything is written, when a finished run was made with another config."""
    for where in (kept_dir(cfg), run_dir):
        path = where / "results.json"
        if path.is_file():
            results = json.loads(path.read_text())
            wrong = disagreement(results.get("config", {}), cfg)
            if wrong:
                raise ValueError(
                    f"study {cfg.study.name!r}: {where} holds a finished run with {wrong}; move it aside "
                    f"to train the study's run again")
            return "done", results
    if (run_dir / "checkpoints" / "last.pt").is_file():
        check_stopped_config(run_dir, cfg)
        return "resume", run_dir
    set_aside_unstarted(run_dir)
    packed = stopped_dir(cfg)
    from ..training import carry

    if carry.is_stopped(packed):  # packed on another machine (`report --study NAME --pack-from RUNS_DIR`)
        check_stopped_config(packed, cfg)
        carry.unpack(packed, run_dir)
        print(f"{run_dir}: continuing the stopped run packed in {packed}", flush=True)
        return "resume", run_dir
    return "fresh", run_dir


def check_stopped_config(run_dir: Path, cfg: StudyRunConfig) -> None:
    from omegaconf import OmegaConf

    saved = run_dir / "config.yaml"
    wrong = disagreement(OmegaConf.to_container(OmegaConf.load(saved)), cfg) if saved.is_file() else None
    if wrong:
        raise ValueError(f"study {cfg.study.name!r}: {run_dir} holds a stopped run with {wrong}; move it "
                         f"aside to train the study's run again")


def set_aside_unstarted(run_dir: Path) -> None:
    """A run folder that holds files but no checkpoint (stopped before its first one): nothing to
    resume, and a fresh run refuses a folder that holds files. Set it aside, not deleted: its log and
    config stay readable."""
    if run_dir.is_dir() and any(run_dir.iterdir()) and not (run_dir / "checkpoints" / "last.pt").is_file():
        aside = run_dir.with_name(f"{run_dir.name}.incomplete-{time.strftime('%Y%m%d-%H%M%S')}")
        run_dir.rename(aside)
        print(f"{run_dir} had no checkpoint: moved to {aside}, starting afresh", flush=True)


def keep(run_dir: Path, dest: Path, policies: bool = True, curves: bool = True) -> None:
    """The small artefacts of a finished run, for the repository: no replay-buffer checkpoint and
    no TensorBoard log; with `policies`, its greedy policies (checkpoints/policy.pt) and its own
    figures, without them its results only; with `curves`, every training episode's N_step
    (training_curves.npz) (docs/results_policy.md). Written beside `dest` and renamed into place,
    so a kept run is whole."""
    tmp = dest.with_name(f".{dest.name}.keeping")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    for f in KEPT_FILES:
        if (run_dir / f).is_file() and (curves or f != "training_curves.npz"):
            shutil.copy2(run_dir / f, tmp / f)
    if policies:
        (tmp / "checkpoints").mkdir()
        shutil.copy2(run_dir / "checkpoints" / "policy.pt", tmp / "checkpoints" / "policy.pt")
        if (run_dir / "figures").is_dir():
            shutil.copytree(run_dir / "figures", tmp / "figures")
    if dest.exists():
        shutil.rmtree(dest)
    tmp.rename(dest)


def study_setting(name: str, key: str, default: Any = None) -> Any:
    """The `study.<key>` that conf/study/<name>.yaml sets, or `default`."""
    from omegaconf import OmegaConf

    path = CONF_DIR / "study" / f"{name}.yaml"
    return OmegaConf.load(path).get("study", {}).get(key, default) if path.is_file() else default


def study_summary(name: str) -> Optional[str]:
    """The `study.summary` that conf/study/<name>.yaml sets, or None."""
    return study_setting(name, "summary")


def add_provenance(out: Path, kept: list[str], command: Optional[str] = None, what: str = "runs kept") -> None:
    """One entry in <out>/PROVENANCE.md per call that kept runs (or added an evaluation study's rows):
    a later call may only add runs."""
    root = CONF_DIR.parent
    git = lambda *a: subprocess.run(["git", *a], capture_output=True, text=True, cwd=root).stdout.strip()  # noqa: E731
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", "cppomdp_rl", "conf", "pyproject.toml")
    path = out / "PROVENANCE.md"
    gap = "\n" if path.is_file() and not path.read_text().endswith("\n\n") else ""
    with open(path, "a") as f:
        f.write(f"{gap}## {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n\n"
                f"command: `{command or 'python -m cppomdp_rl ' + ' '.join(sys.argv[1:])}`\n\n"
                f"commit: {git('rev-parse', 'HEAD') or 'unknown'}"
                f"{' (with uncommitted changes to the code or configs)' if dirty else ''}\n\n"
                f"machine: {platform.platform()}, {cpu_name()}, {os.cpu_count()} CPUs\n\n"
                f"{what} by this call: {', '.join(kept)}\n\n")


def write_outputs(name: str, out: Path, page_dir: Optional[Path], summary: Optional[str] = None) -> None:
    """From a study's kept runs in `out`: its report and page (cppomdp_rl/studies/report.py), then its own summary."""
    from . import report

    report.write_study(name, out, page_dir / f"{name}.md" if page_dir else None)
    if summary:
        summary_function(summary)(out)


def collect(name: str, runs_dir: Path, results_dir: Path, page_dir: Optional[Path],
            summary: Optional[str] = None, command: Optional[str] = None,
            stopped_root: Optional[Path] = None, keep_policies: Optional[bool] = None,
            keep_curves: Optional[bool] = None) -> list[str]:
    """Keeps the study's finished runs that are not kept yet, then writes its report and page and
    calls its `summary` function. Returns the names of the runs it kept. A kept run's packed copy in
    `stopped_root/<name>/` (if given) is removed: it is finished. `keep_policies`, `keep_curves`
    None: the `study.keep_policies`, `study.keep_curves` of conf/study/<name>.yaml (default true)."""
    setting = lambda key, given: bool(study_setting(name, key, True)) if given is None else given  # noqa: E731
    keep_policies, keep_curves = setting("keep_policies", keep_policies), setting("keep_curves", keep_curves)
    out = results_dir / name
    newly = []
    for results in sorted((runs_dir / name).glob("*/results.json")):
        run = results.parent
        if not (out / run.name / "results.json").is_file():
            out.mkdir(parents=True, exist_ok=True)
            keep(run, out / run.name, policies=keep_policies, curves=keep_curves)
            newly.append(run.name)
        if stopped_root is not None and (stopped_root / name / run.name).is_dir():
            shutil.rmtree(stopped_root / name / run.name)
    if out.is_dir() and any(out.glob("*/results.json")):
        write_outputs(name, out, page_dir, summary)
    if newly:
        add_provenance(out, newly, command)
    return newly


def pack_stopped(name: str, runs_dir: Path, stopped_root: Path, exact: bool = False) -> list[tuple[str, dict | None]]:
    """Packs each of the study's stopped runs in `runs_dir/<name>/` (a checkpoint, no results.json)
    into `stopped_root/<name>/<run>/` without replay buffers (training/carry.py), so that the study
    continues them on another machine; with `exact`, from their last phase boundary. Returns (run,
    where it stood) for each, None where `exact` found no phase boundary checkpoint (carry.pack)."""
    from ..training import carry

    packed = []
    for last in sorted((runs_dir / name).glob("*/checkpoints/last.pt")):
        run = last.parent.parent
        if carry.is_stopped(run):
            packed.append((run.name, carry.pack(run, stopped_root / name / run.name, exact)))
    return packed


try:  # Hydra's callback API (hydra-core >= 1.1)
    from hydra.experimental.callback import Callback
except ImportError:  # pragma: no cover
    Callback = object


class StudyCallback(Callback):
    """After a study's multirun (every launcher: basic, joblib, submitit): keep and report."""

    def on_multirun_end(self, config, **kwargs) -> None:
        s = config.study
        if s.name is None:
            return
        newly = collect(s.name, Path(s.runs_dir), Path(s.results_dir), Path(s.page) if s.page else None,
                        s.summary, stopped_root=Path(s.stopped_dir), keep_policies=s.get("keep_policies", True),
                        keep_curves=s.get("keep_curves", True))
        print(f"study {s.name}: kept {len(newly)} new run(s) in {Path(s.results_dir) / s.name}"
              + (f"; page {Path(s.page) / (s.name + '.md')}" if s.page else ""))


__all__ = ["plan", "keep", "collect", "pack_stopped", "stopped_dir", "write_outputs", "summary_function", "study_summary", "study_setting", "add_provenance", "differences", "disagreement", "set_aside_unstarted", "StudyCallback"]
