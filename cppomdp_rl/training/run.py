"""One experiment end to end: validate, train (or resume), evaluate, write figures and results."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from ..config import TrainConfig, validate
from . import checkpoint, figures
from .evaluation import evaluate
from .trainer import Trainer, curve

CONFIG_FILE = "config.yaml"


def load_run_config(run_dir: Path) -> TrainConfig:
    path = Path(run_dir) / CONFIG_FILE
    if not path.is_file():
        raise ValueError(f"resume={str(run_dir)!r} is invalid: no {CONFIG_FILE} in that directory")
    schema = OmegaConf.structured(TrainConfig)
    return validate(OmegaConf.to_object(OmegaConf.merge(schema, OmegaConf.load(path))))


def save_policies(trainer: Trainer, path: Path) -> None:
    checkpoint.save(path, {"format": 1, **{g: l.policy_state_dict() for g, l in trainer.learners.items()}})


def run_experiment(cfg: TrainConfig, run_dir: Path) -> dict:
    run_dir = Path(run_dir)
    if cfg.resume:
        run_dir = Path(cfg.resume)
        saved = load_run_config(run_dir)  # validated before anything is written
        state = checkpoint.load(run_dir / "checkpoints" / "last.pt")
        cfg = saved
    else:
        cfg, state = validate(cfg), None  # a TrainConfig built in code has not met `to_dataclass`
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    run_dir.mkdir(parents=True, exist_ok=True)
    if state is None:
        (run_dir / CONFIG_FILE).write_text(OmegaConf.to_yaml(OmegaConf.structured(cfg)))
    trainer = Trainer(cfg, run_dir)
    if state is not None:
        trainer.load(state)
        print(f"resuming {run_dir} at phase {trainer.phase_index + 1}/{len(trainer.phases)}, "
              f"episode {trainer.phase_episodes}")
    t0 = time.perf_counter()
    trainer.run()
    train_wall = time.perf_counter() - t0
    save_policies(trainer, run_dir / "checkpoints" / "policy.pt")

    b = cfg.budget
    eval_seed = (cfg.seed + 1_000_003) % (2**31)  # test grids differ from every training chunk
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
        "phases": trainer.records, "train_wall_s": train_wall, "eval_wall_s": eval_wall,
        "machine": {"platform": platform.platform(), "torch": torch.__version__, "threads": torch.get_num_threads(),
                    "device": cfg.device},
        "evaluation": {k: v for k, v in learned.items() if k != "n_step_all"},
        "oracle_planner": {k: v for k, v in planner.items() if not k.startswith("heatmap") and k != "n_step_all"},
    }
    (run_dir / "results.json").write_text(json.dumps(result, indent=1))
    np.save(run_dir / "n_step_test.npy", np.asarray(learned["n_step_all"], dtype=np.int16))
    write_outputs(cfg, trainer, learned, planner, run_dir)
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
    metrics = {f"hparam/{k}": v for k, v in learned.items() if isinstance(v, float)}
    lg.experiment.add_hparams(trainer.hparams(), metrics, run_name="hparams")
    lg.experiment.flush()


__all__ = ["run_experiment", "load_run_config"]
