"""Checkpoints: written atomically (temp file, then rename; `write_atomic` also writes the run's
other files), read with `weights_only=True`, and verified on load against a SHA-256 over every
tensor and value they hold.

The checksum lives inside the file (key "sha256"), so the file and its checksum are replaced by one
rename: a separate sidecar could be left one write behind by a kill between two renames. torch's
zip reader does not check its CRCs: without the checksum a garbled tensor loads silently.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

import torch

CHECKSUM = "sha256"
TEMP_GLOB = ".*.tmp"  # write_atomic's temp files: .<name>.<random>.tmp


class CheckpointError(RuntimeError):
    pass


def digest(state) -> str:
    """SHA-256 over a state's keys, values and tensors (dtype, shape and bytes), in order."""
    h = hashlib.sha256()
    _feed(h, state)
    return h.hexdigest()


def _feed(h, x) -> None:
    if isinstance(x, torch.Tensor):
        t = x.detach().cpu().contiguous()
        h.update(f"T{t.dtype}{tuple(t.shape)}".encode())
        h.update(t.reshape(-1).view(torch.uint8).numpy())
    elif isinstance(x, dict):
        h.update(f"D{len(x)}".encode())
        for k, v in x.items():
            _feed(h, k)
            _feed(h, v)
    elif isinstance(x, (list, tuple)):
        h.update(f"L{len(x)}".encode())
        for v in x:
            _feed(h, v)
    else:  # str, int, float, bool, None
        h.update(f"S{type(x).__name__}:{x!r};".encode())


def remove_stale_temps(folder: Path) -> None:
    """The temp files `write_atomic` left below `folder` when its process was killed mid-write (kill
    -9 cannot clean up after itself). Call only while holding the folder (run.py's lock): then no
    other writer is using them."""
    for stale in Path(folder).rglob(TEMP_GLOB):
        stale.unlink(missing_ok=True)


def write_atomic(path: Path, write) -> None:
    """`write(f)` into a temp file beside `path`, then one rename over `path`: a reader (a resume, a
    report) sees the old file or the new one, never a part of one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)  # atomic on POSIX
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save(path: Path, state: dict) -> None:
    state = {**state, CHECKSUM: digest(state)}
    write_atomic(path, lambda f: torch.save(state, f))


def load(path: Path, allow_unchecked: bool = False) -> dict:
    """The verified state (without its checksum). `allow_unchecked`: accept a file written before
    checksums (the committed policy.pt files); a checksum that is there is always verified."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"no checkpoint at {path}")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # truncated or corrupt files fail inside the unpickler or zip reader
        raise CheckpointError(f"checkpoint {path} is corrupt or truncated ({type(e).__name__}: {e})") from e
    if not isinstance(state, dict) or "format" not in state:
        raise CheckpointError(f"checkpoint {path} is not a cppomdp_rl checkpoint")
    stored = state.pop(CHECKSUM, None)
    if stored is None and not allow_unchecked:
        raise CheckpointError(f"checkpoint {path} has no checksum (written by an older version): it cannot be verified")
    if stored is not None and stored != digest(state):
        raise CheckpointError(f"checkpoint {path} is corrupt: its contents do not match the SHA-256 saved with them")
    return state
