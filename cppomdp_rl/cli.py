"""What the command lines share: a known error exits 2 with its message, Ctrl-C exits 130."""

from __future__ import annotations

import sys
from typing import Callable

from omegaconf import OmegaConf


def quiet_torchrl() -> None:
    """TorchRL logs an INFO line, with raw ANSI colours, each time a replay storage is allocated: noise
    in a run's output and in a redirected log. Its warnings still show."""
    import logging

    logging.getLogger("torchrl").setLevel(logging.WARNING)


def run_cli(run: Callable, cfg, interrupted: str) -> None:
    """`run(cfg as a dataclass)`; a ValueError or CheckpointError exits 2 naming the problem, and a
    KeyboardInterrupt exits 130 with `interrupted` instead of a traceback."""
    from .training.checkpoint import CheckpointError

    from .config import reject_unknown_keys

    quiet_torchrl()
    try:
        reject_unknown_keys(cfg)
        run(OmegaConf.to_object(cfg))
    except (ValueError, CheckpointError) as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print(f"interrupted: {interrupted}", file=sys.stderr)
        sys.exit(130)


def is_run_folder(path: Path) -> bool:
    """A run's own folder: config.yaml beside results.json or checkpoints/ (training/run.py writes them)."""
    return (path / "config.yaml").is_file() and ((path / "results.json").is_file() or (path / "checkpoints").is_dir())


def check_output(key: str, paths: list[Path], overwrite: bool) -> None:
    """A ValueError naming `key`, before any work, unless every path can be written: its folder exists,
    it lies in no run's folder (only the run's own writer writes there), and it is a new file or
    `overwrite=true` says that the existing one may be replaced. The same rule for every CLI."""
    for path in paths:
        parent = path.resolve().parent
        if not parent.is_dir():
            raise ValueError(f"{key}={str(path)!r} is invalid: its folder {str(parent)!r} does not exist")
        run = next((d for d in (parent, *parent.parents) if is_run_folder(d)), None)
        if run is not None:
            raise ValueError(f"{key}={str(path)!r} is invalid: it lies inside the run folder {str(run)!r}, which "
                             "only the run itself writes; choose a path outside it")
        if path.exists() and not overwrite:
            raise ValueError(f"{key}={str(path)!r} is invalid: the file exists; pass overwrite=true to replace it")
