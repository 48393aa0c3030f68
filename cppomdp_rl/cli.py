"""What the command lines share: a known error exits 2 with its message, Ctrl-C exits 130."""

from __future__ import annotations

import sys
from typing import Callable

from omegaconf import OmegaConf


def run_cli(run: Callable, cfg, interrupted: str) -> None:
    """`run(cfg as a dataclass)`; a ValueError or CheckpointError exits 2 naming the problem, and a
    KeyboardInterrupt exits 130 with `interrupted` instead of a traceback."""
    from .training.checkpoint import CheckpointError

    try:
        run(OmegaConf.to_object(cfg))
    except (ValueError, CheckpointError) as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print(f"interrupted: {interrupted}", file=sys.stderr)
        sys.exit(130)
