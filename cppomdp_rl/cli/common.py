"""What the command lines share: a refused input exits 2 with `error: <message>`, Hydra's own
config errors included; a crash keeps its traceback and exits 1; Ctrl-C exits 130."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, NamedTuple, Optional

from omegaconf import OmegaConf

from ..config import MAX_SEED, check_device
from ..envs import EnvConfig


@dataclass
class PlayConfig:
    """Who plays on which grids, as `cli.evaluate` and `cli.render` both take it: a finished run's
    greedy policies (`run_dir`, with the sender of its last phase) or a named `robot` with the
    heuristic `sender` on `env.*`."""
    run_dir: Optional[str] = None
    # "random", "oracle" (plans on the true map) or "belief" (plans on the robot's own view); omitted:
    # the run's learned robot with run_dir, the oracle planner without. With run_dir, a named robot
    # plays with the run's (learned) sender.
    robot: Optional[str] = None
    sender: str = "closest"  # without run_dir: a heuristic sender name
    seed: int = 12345
    device: str = "cpu"
    env_backend: str = "auto"  # the simulator's step (see TrainConfig.env_backend)
    overwrite: bool = False  # out= may replace existing files
    env: EnvConfig = field(default_factory=EnvConfig)


def check_play(pc: PlayConfig, robots: tuple[str, ...]) -> None:
    if not 0 <= pc.seed <= MAX_SEED:
        raise ValueError(f"seed={pc.seed!r} is invalid: must be an integer in [0, 2**63-1]")
    check_device(pc.device)
    if pc.robot is not None and pc.robot not in robots:
        raise ValueError(f"robot={pc.robot!r} is invalid: must be one of {robots} (or omitted with run_dir)")


class Players(NamedTuple):
    env: EnvConfig
    sender: object  # the sender module
    learned: Optional[object]  # the run's greedy robot policy; None without run_dir
    name: str  # the robot: "learned", or a planner's / a reference's name
    seed: int  # the sender's (and the test grids') seed
    run: Optional[tuple]  # load_run's (run config, sender factory); None without run_dir


def players(pc: PlayConfig, seed_of=lambda cfg, seed: seed) -> Players:
    """Who plays, from `pc`. `seed_of(run config, pc.seed)` picks the seed for a run (its own test
    grids, say)."""
    from ..senders import make_sender
    from ..training.load import load_run

    if pc.run_dir:
        cfg, learned, sender_for = load_run(Path(pc.run_dir), pc.device)
        seed = seed_of(cfg, pc.seed)
        return Players(cfg.env, sender_for(seed), learned, pc.robot or "learned", seed, (cfg, sender_for))
    env_cfg = pc.env.validate()
    return Players(env_cfg, make_sender(pc.sender, env_cfg, seed=pc.seed), None, pc.robot or "oracle", pc.seed, None)


def hydra_entry(main: Callable) -> None:
    """Calls a `@hydra.main` function so that a config Hydra refuses (a misspelt key, a wrong type, an
    unknown group option, a bad override) exits 2 with `error: <message>` like the project's own
    checks, not 1 with a hint about HYDRA_FULL_ERROR, so that a script can tell a bad config from a
    crash. Hydra reports its errors itself unless HYDRA_FULL_ERROR=1, which makes it raise them; set
    here, and a user's own HYDRA_FULL_ERROR=1 keeps every traceback."""
    import os

    from hydra.errors import CompactHydraException
    from omegaconf.errors import OmegaConfBaseException

    before = os.environ.get("HYDRA_FULL_ERROR")
    wants_traces = before == "1"
    os.environ["HYDRA_FULL_ERROR"] = "1"
    try:
        main()
    except (CompactHydraException, OmegaConfBaseException) as e:
        if wants_traces:
            raise
        message = str(e)
        if e.__cause__ is not None and str(e.__cause__) not in message:
            message += f"\n{e.__cause__}"
        # Hydra's hint for a misspelt key is to add it with '+', which the schema refuses as well
        message = "\n".join(line for line in message.splitlines() if not line.startswith("To append to your config"))
        print(f"error: {message}", file=sys.stderr)
        sys.exit(2)
    finally:
        if before is None:
            os.environ.pop("HYDRA_FULL_ERROR", None)
        else:
            os.environ["HYDRA_FULL_ERROR"] = before


def quiet_torchrl() -> None:
    """TorchRL logs an INFO line, with raw ANSI colours, each time a replay storage is allocated: noise
    in a run's output and in a redirected log. Its warnings still show."""
    import logging

    logging.getLogger("torchrl").setLevel(logging.WARNING)


def run_cli(run: Callable, cfg, interrupted: str) -> None:
    """`run(cfg as a dataclass)`; a ValueError or CheckpointError exits 2 naming the problem, and a
    KeyboardInterrupt exits 130 with `interrupted` instead of a traceback."""
    from ..config import reject_unknown_keys
    from ..training.checkpoint import CheckpointError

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
