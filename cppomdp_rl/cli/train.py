"""The train command, `python -m cppomdp_rl +experiment=djcc_muling [key=value ...]`: train, evaluate, report
(cppomdp_rl/__main__.py runs it)."""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from ..config import CONF_DIR
from ..studies.config import register_configs, to_dataclass
from .common import quiet_torchrl

register_configs()


def _drop_if_empty(path: Path) -> None:
    """Hydra creates its run directory and the parents it lacks (outputs/<experiment>/) before the
    job starts; a run that wrote nothing there (a rejected config, or `resume=` writing into the
    resumed directory) removes them again while empty, up to the working directory."""
    path, top = path.resolve(), Path.cwd().resolve()
    for d in [path, *path.parents] if top in path.parents else [path]:
        if d == top:
            break
        try:
            d.rmdir()  # only ever removes an empty directory
        except OSError:
            break


def _interrupted(message: str, run_dir: Path) -> None:
    hint = (f"\nresume with: python -m cppomdp_rl resume={run_dir}"
            if (run_dir / "checkpoints" / "last.pt").is_file() else "")
    print(f"\ninterrupted: {message}{hint}", file=sys.stderr)  # below the progress bar's line, not on it
    sys.exit(130)


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def main(cfg: DictConfig) -> float:
    from ..learners.dqn import NonFiniteLoss
    from ..training.checkpoint import CheckpointError
    from ..training.run import check_resume_overrides, run_experiment
    from ..training.trainer import Interrupted

    quiet_torchrl()
    hydra_dir = Path(HydraConfig.get().runtime.output_dir)
    out = hydra_dir
    try:
        train_cfg = to_dataclass(cfg)  # range checks: before anything is written
        if train_cfg.study.name is not None and not train_cfg.resume:
            from ..studies.training_study import plan

            action, arg = plan(train_cfg, hydra_dir)  # a finished run is skipped, a stopped one resumed
            if action == "done":
                _drop_if_empty(hydra_dir)  # a run kept in the results, none trained here
                ev = arg["evaluation"]
                print(f"{train_cfg.study.name}/{train_cfg.study.run}: already done (N_step median "
                      f"{ev['n_step_p50']:.0f}, success {ev['success_rate']:.1%}); nothing trained")
                return ev["n_step_mean"]
            if action == "resume":
                train_cfg.resume = str(arg)
        elif train_cfg.resume:
            check_resume_overrides(HydraConfig.get().overrides.task)
            out = Path(train_cfg.resume)
            _drop_if_empty(hydra_dir)  # a resume writes into its own run's folder
        result = run_experiment(train_cfg, out)
    except (ValueError, CheckpointError) as e:
        _drop_if_empty(hydra_dir)
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    except NonFiniteLoss as e:
        print(f"error: training diverged: {e}. The last good checkpoint is kept.", file=sys.stderr)
        sys.exit(1)
    except Interrupted as e:
        _interrupted(str(e), out)
    except KeyboardInterrupt:  # outside training (the evaluation, say): training handles its own signals
        _drop_if_empty(hydra_dir)
        _interrupted("stopped by a signal outside training; results.json is not written", out)
    ev = result["evaluation"]
    print(f"\n{result['experiment']}: N_step median {ev['n_step_p50']:.0f} (mean {ev['n_step_mean']:.1f}), "
          f"success {ev['success_rate']:.1%}; oracle planner median {result['oracle_planner']['n_step_p50']:.0f}")
    print(f"results:     {out / 'results.json'}\nfigures:     {out / 'figures'}\n"
          f"checkpoints: {out / 'checkpoints'}\ndashboards:  tensorboard --logdir {out / 'tensorboard'}")
    return ev["n_step_mean"]


if __name__ == "__main__":
    from .common import hydra_entry

    hydra_entry(main)
