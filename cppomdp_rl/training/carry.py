"""A stopped run, carried to another machine without its replay buffers.

A Table II run trains for hours longer than a machine may be held, and its `last.pt` is hundreds
of MB, almost all replay buffer (docs/performance.md, "Checkpoints"). `pack` writes the run's
config and its last checkpoint less the buffers: networks, optimizers, ε, counters, torch's RNG
and the training curves, a few MB, small enough for the repository. A study finds the packed run
in `<study.stopped_dir>/<study>/<run>/` and resumes it (cppomdp_rl/studies/training_study.py, `plan`); a plain run
resumes it with `resume=<a copy of the folder>`.

What it gives up. Every phase starts by emptying its group's buffer (`clear_buffer_each_phase`)
and every chunk starts from grids reset from its own seed, so a run packed at a phase boundary
resumes exactly: the dropped transitions would never be sampled again. Packed inside a phase, the
training group refills its buffer from the next chunk on (no gradient step until `warmup`
transitions are back), so the resumed run departs from the uninterrupted one; the checkpoint says
so (`carried`), and so does the finished run's results.json. `pack(..., exact=True)` carries the
buffer-free copy the trainer writes at every phase boundary (`checkpoints/phase_start.pt`)
instead: exact, at the cost of training the partial phase again.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from . import checkpoint
from .rounds import phases_of
from .run import CONFIG_FILE, load_run_config
from .trainer import PHASE_START, without_buffers

LAST = Path("checkpoints") / "last.pt"


def dropped_transitions(state: dict, cfg) -> list[str]:
    """The groups whose buffer the run would sample again: the training group inside its phase,
    and any group that keeps its buffer across phases (`clear_buffer_each_phase: false`)."""
    phases = phases_of(cfg)
    i, done = state["phase_index"], state["phase_episodes"]
    inside = phases[i].group if i < len(phases) and 0 < done < phases[i].episodes else None
    return [g for g in state["learners"]
            if g == inside or not getattr(cfg, g).clear_buffer_each_phase]


def pack(run_dir: Path, dest: Path, exact: bool = False) -> dict | None:
    """Writes `run_dir`'s config and buffer-free last checkpoint into `dest` (replaced whole, by one
    rename); with `exact`, its checkpoint at the last phase boundary instead (None, and nothing
    written, where there is none: still in its first phase, or trained before phase_start.pt). Returns the `carried` entry it added: where
    the run stood, what was dropped."""
    run_dir, dest = Path(run_dir), Path(dest)
    cfg = load_run_config(run_dir)
    source = LAST.with_name(PHASE_START) if exact else LAST
    if exact and not (run_dir / source).is_file():
        return None
    state = without_buffers(checkpoint.load(run_dir / source))
    lost = dropped_transitions(state, cfg)
    phase = state["records"][state["phase_index"]]["tag"] if state["phase_index"] < len(state["records"]) else "end"
    entry = {"phase": phase, "phase_episodes": state["phase_episodes"],
             "episodes": sum(r["episodes"] for r in state["records"]), "exact": not lost, "buffers_lost": lost}
    state["carried"] = [*state.get("carried", []), entry]
    tmp = dest.with_name(f".{dest.name}.packing")
    shutil.rmtree(tmp, ignore_errors=True)
    (tmp / LAST.parent).mkdir(parents=True)
    shutil.copy2(run_dir / CONFIG_FILE, tmp / CONFIG_FILE)
    checkpoint.save(tmp / LAST, state)
    if dest.exists():
        shutil.rmtree(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp.rename(dest)
    return entry


def unpack(src: Path, run_dir: Path) -> None:
    """Copies a packed run into `run_dir` (which must hold no checkpoint) so that it resumes there."""
    src, run_dir = Path(src), Path(run_dir)
    checkpoint.load(src / LAST)  # verified before anything is copied
    if (run_dir / LAST).exists():
        raise ValueError(f"{run_dir} already holds a checkpoint: it is not replaced by the packed run in {src}")
    (run_dir / LAST.parent).mkdir(parents=True, exist_ok=True)
    shutil.copy2(src / CONFIG_FILE, run_dir / CONFIG_FILE)
    shutil.copy2(src / LAST, run_dir / LAST)


def is_stopped(run_dir: Path) -> bool:
    return (Path(run_dir) / LAST).is_file() and not (Path(run_dir) / "results.json").is_file()


__all__ = ["pack", "unpack", "is_stopped", "dropped_transitions"]
