"""One experiment end to end: validate, train (or resume), evaluate, write figures and results."""

from __future__ import annotations

import fcntl
import json
import os
import platform
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from ..config import TrainConfig, validate
from ..config.keys import CONTEXT_SECTIONS, RESUME_OVERRIDES
from ..learners import config_class_of
from ..machine import cpu_name, keep_freed_memory, native_bf16, resolve_precision
from . import checkpoint, figures
from .evaluation import evaluate, evaluation_seed
from .trainer import Trainer, curve

CONFIG_FILE = "config.yaml"


def load_run_config(run_dir: Path, key: str = "resume", schema: type = TrainConfig) -> TrainConfig:
    """A run's validated config.yaml as a `schema` (TrainConfig, or the train command's extension of
    it); a ValueError naming `key` (the option that gave `run_dir`) without one. The sections that
    say where the run belongs (keys.CONTEXT_SECTIONS: the study) are read only where `schema` has them."""
    path = Path(run_dir) / CONFIG_FILE
    if not path.is_file():
        raise ValueError(f"{key}={str(run_dir)!r} is invalid: no {CONFIG_FILE} in that directory")
    saved = OmegaConf.load(path)
    known = set(schema.__dataclass_fields__)
    for section in CONTEXT_SECTIONS:
        if section in saved and section not in known:
            saved.pop(section)
    base = OmegaConf.structured(schema)
    for group in ("robot", "sensors"):  # each group's learner, as its recorded keys say (PQN's extend DQN's)
        if group in saved:
            base[group] = OmegaConf.structured(config_class_of(saved[group].keys()))
    return validate(OmegaConf.to_object(OmegaConf.merge(base, saved)))


def check_resume_overrides(overrides: list[str]) -> None:
    """A ValueError naming the first command-line override given with resume= that is not in
    RESUME_OVERRIDES: a resumed run keeps the config it started with, not a silently dropped one."""
    for o in overrides:
        key = o.lstrip("+~").split("=", 1)[0]
        if key not in ("resume", *RESUME_OVERRIDES):
            raise ValueError(f"{o} is invalid with resume=: a resumed run keeps its own {CONFIG_FILE}; only "
                             f"{' and '.join(RESUME_OVERRIDES)} may be given")


@contextmanager
def own_folder(run_dir: Path, fresh: bool):
    """Holds `run_dir` for this process while the run writes there: one run, one folder.

    The lock is a flock on the directory, which the kernel drops when the process ends, even by
    kill -9. A fresh run also needs the folder empty: one that holds files is another run's (or
    what is left of it), and only resume= may write there; a resume first removes the temp files
    a killed writer left."""
    run_dir.mkdir(parents=True, exist_ok=True)
    fd = os.open(run_dir, os.O_RDONLY)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ValueError(f"run directory {str(run_dir)!r} is in use by another running process") from None
        held = sorted(p.name for p in run_dir.iterdir())
        if fresh and held:
            raise ValueError(f"run directory {str(run_dir)!r} already holds {', '.join(held)}: a run writes only into "
                             f"a folder of its own (resume={run_dir} continues the run there)")
        if not fresh:
            checkpoint.remove_stale_temps(run_dir)
        yield
    finally:
        os.close(fd)


def write_text(path: Path, text: str) -> None:
    checkpoint.write_atomic(path, lambda f: f.write(text.encode()))


def save_policies(trainer: Trainer, path: Path) -> None:
    checkpoint.save(path, {"format": 1, **{g: l.policy_state_dict() for g, l in trainer.learners.items()}})


def run_experiment(cfg: TrainConfig, run_dir: Path) -> dict:
    """Trains, evaluates and writes the run into `run_dir`, a folder of its own. With cfg.resume, the
    run in that folder goes on instead, with its own config.yaml; of `cfg`, only the keys in
    RESUME_OVERRIDES are used."""
    cfg, resume = validate(cfg), bool(cfg.resume)  # a TrainConfig built in code has not met `to_dataclass`
    cfg.precision = resolve_precision(cfg.precision, cfg.device)  # written resolved: a resume keeps it
    if resume:
        run_dir = Path(cfg.resume)
        saved = load_run_config(run_dir, schema=type(cfg))  # validated before anything is written
        for key in RESUME_OVERRIDES:
            setattr(saved, key, getattr(cfg, key))
        cfg = saved
    run_dir = Path(run_dir)
    with own_folder(run_dir, fresh=not resume):
        return train_and_evaluate(cfg, run_dir, resume)


def train_and_evaluate(cfg: TrainConfig, run_dir: Path, resume: bool) -> dict:
    last = run_dir / "checkpoints" / "last.pt"
    state = checkpoint.load(last) if resume else None
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    keeps_freed = cfg.keep_freed_memory and keep_freed_memory()  # the same numbers, fewer page faults (machine.py)
    if state is None:
        write_text(run_dir / CONFIG_FILE, OmegaConf.to_yaml(OmegaConf.structured(cfg)))
    trainer = Trainer(cfg, run_dir)
    if state is not None:
        trainer.load(state, last)  # checks that it is this run's checkpoint, before anything is written
        if (run_dir / "results.json").is_file():  # written last: the run is finished
            print(f"{run_dir} is a finished run (results.json): nothing to resume, no file changed")
            return json.loads((run_dir / "results.json").read_text())
        print(f"resuming {run_dir} at phase {trainer.phase_index + 1}/{len(trainer.phases)}, "
              f"episode {trainer.phase_episodes}"
              + ("" if not trainer.carried or trainer.carried[-1]["exact"] else
                 f"; carried without the replay buffers of {', '.join(trainer.carried[-1]['buffers_lost'])}, "
                 "which start empty (not the uninterrupted run's trajectory)"))
    trainer.run()
    save_policies(trainer, run_dir / "checkpoints" / "policy.pt")

    b = cfg.budget
    eval_seed = evaluation_seed(cfg.seed)
    robot = trainer.learners["robot"].greedy
    t1 = time.perf_counter()
    learned = evaluate(cfg.env, robot, trainer.final_sender(eval_seed), b.n_test, b.eval_envs, eval_seed, cfg.device,
                       cfg.env_backend)
    planner = evaluate(cfg.env, "oracle", trainer.final_sender(eval_seed), b.planner_n_test or b.n_test, b.eval_envs,
                       eval_seed, cfg.device, cfg.env_backend)
    eval_wall = time.perf_counter() - t1

    result = {
        "experiment": cfg.experiment, "scenario": cfg.env.task, "strategy": cfg.strategy.name, "seed": cfg.seed,
        "config": OmegaConf.to_container(OmegaConf.structured(cfg)),
        "phases": trainer.records, "train_wall_s": trainer.train_wall_s, "eval_wall_s": eval_wall,
        "machine": {"platform": platform.platform(), "cpu": cpu_name(), "torch": torch.__version__,
                    "threads": torch.get_num_threads(), "device": cfg.device,
                    "native_bf16": native_bf16(cfg.device), "precision": cfg.precision, "compile": cfg.compile,
                    "malloc_keeps_freed": keeps_freed},
        "evaluation": {k: v for k, v in learned.items() if k != "n_step_all"},
        "oracle_planner": {k: v for k, v in planner.items() if not k.startswith("heatmap") and k != "n_step_all"},
    }
    if trainer.carried:  # packed without its buffers to go on elsewhere (carry.py): where, and whether exactly
        result["carried"] = trainer.carried
    n_step = np.asarray(learned["n_step_all"], dtype=np.int16)
    checkpoint.write_atomic(run_dir / "n_step_test.npy", lambda f: np.save(f, n_step))
    write_outputs(cfg, trainer, learned, planner, run_dir)
    write_text(run_dir / "results.json", json.dumps(result, indent=1))  # last: it marks the run finished
    return result


def write_outputs(cfg: TrainConfig, trainer: Trainer, learned: dict, planner: dict, run_dir: Path) -> None:
    lg = trainer.logger
    for k, v in learned.items():
        if isinstance(v, float):
            lg.log_scalar(f"eval/{k}", v, step=0)
    for k, v in planner.items():
        if isinstance(v, float):
            lg.log_scalar(f"eval_oracle_planner/{k}", v, step=0)
    name = f"{cfg.strategy.name.upper()} · {cfg.env.task}"
    curves = [(p.tag, curve(trainer.curves[p.index], max(50, len(trainer.curves[p.index]) // 40)))
              for p in trainer.phases]
    # Every training episode's N_step by phase, for curves pooled over seeds (cppomdp_rl/studies/reproduction.py).
    np.savez_compressed(run_dir / "training_curves.npz",
                        **{p.tag: np.asarray(trainer.curves[p.index], dtype=np.int16) for p in trainer.phases})
    if cfg.figures:
        fig_dir = run_dir / "figures"
        fig_dir.mkdir(exist_ok=True)
        figs = {
            "n_step_boxplot": figures.boxplot({cfg.strategy.name.upper(): learned["n_step_all"],
                                               "oracle planner": planner["n_step_all"]},
                                              fig_dir / "n_step_boxplot.png", name),
            "heatmaps": figures.heatmaps(np.asarray(learned["heatmap_visits"]), np.asarray(learned["heatmap_blocks"]),
                                         cfg.env.blocks_per_side, fig_dir / "heatmaps.png", name),
            "training_curve": figures.training_curve(curves, fig_dir / "training_curve.png", name),
        }
        for tag, fig in figs.items():
            lg.experiment.add_figure(f"figures/{tag}", fig, global_step=0)
        import matplotlib.pyplot as plt

        plt.close("all")
        from ..viz.render import video

        seed = evaluation_seed(cfg.seed)  # one test episode on one grid
        frames = video(cfg.env, trainer.learners["robot"].greedy, trainer.final_sender(seed), seed,
                       device=cfg.device, backend=cfg.env_backend)
        lg.experiment.add_video("eval/episode", frames, global_step=0, fps=4)  # a GIF (moviepy)
    metrics = {f"hparam/{k}": v for k, v in learned.items() if isinstance(v, float)}
    lg.experiment.add_hparams(trainer.hparams(), metrics, run_name="hparams")
    lg.experiment.flush()


__all__ = ["run_experiment", "load_run_config", "check_resume_overrides", "RESUME_OVERRIDES"]
