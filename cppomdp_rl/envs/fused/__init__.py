"""The fused CPU step: `step.cpp`, built on first use by torch.utils.cpp_extension.

`CPPOMDPEnv(backend="fused")` runs each slot as two C++ loops over the grids instead of ~150
tensor ops (docs/performance.md, "Environment throughput"); `backend="torch"` is the tensor step, which runs
on any device; `backend="auto"` (the default) takes the fused step on the CPU when it builds.
The first build takes ~45 s on a 2-core CPU (a C++ compiler and ninja are needed; a line on stderr
says so) and is cached by torch in TORCH_EXTENSIONS_DIR (default ~/.cache/torch_extensions), in a
folder of its own per checkout and source (`build_name`).
"""

from __future__ import annotations

import logging
import os
import shutil
import sys
import warnings
from pathlib import Path

BACKENDS = ("auto", "fused", "torch")
_module = None
_error: Exception | None = None


def load():
    """The compiled module (built once per machine, loaded once per process); raises on failure."""
    global _module, _error
    if _module is None and _error is None:
        try:
            # pip's ninja lives next to the interpreter, which need not be on PATH (make uses .venv/bin/python).
            if shutil.which("ninja") is None:
                os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")
            # Its import warns "No CUDA runtime is found" on CPU-only machines: not needed for a CPU build.
            log = logging.getLogger("torch.utils.cpp_extension")
            level = log.level
            log.setLevel(logging.ERROR)
            try:
                from torch.utils.cpp_extension import load as build
            finally:
                log.setLevel(level)

            source = Path(__file__).with_name("step.cpp")
            name = build_name(source)
            from torch.utils.cpp_extension import _get_build_directory

            if not list(Path(_get_build_directory(name, verbose=False)).glob(f"{name}*.so")):
                print(f"building the fused C++ step {name} (once per checkout and source, ~45 s)", file=sys.stderr,
                      flush=True)
            _module = build(
                name=name,
                sources=[str(source)],
                # No fused multiply-add: the float32 rewards must round exactly as the tensor step's.
                # -fopenmp: at::parallel_for is inline OpenMP code, serial without it; the libgomp.so.1
                # it links against is the one torch has already loaded (same soname), not a second one.
                extra_cflags=["-O3", "-ffp-contract=off", "-fopenmp"],
                extra_ldflags=["-fopenmp"],
                verbose=False,
            )
        except Exception as e:  # noqa: BLE001 - any build failure means "no fused step here"
            _error = e
    if _module is None:
        raise RuntimeError(f"the fused CPU step could not be built: {_error}") from _error
    return _module


def build_name(source: Path) -> str:
    """The extension's name, and so its build folder under TORCH_EXTENSIONS_DIR: keyed by the source's
    bytes and its path. torch's build folder is per name, and its ninja file names the source path, so
    two checkouts sharing one name rebuilt it in turn whenever the other had built last; keyed by
    both, each checkout builds once, and an edited step.cpp builds anew."""
    import hashlib

    digest = hashlib.sha256(source.read_bytes() + str(source.resolve()).encode()).hexdigest()[:12]
    return f"cppomdp_fused_step_{digest}"


def supports(scenario_cls, channel_cls, link=None, n_targets: int = 2) -> bool:
    """True for the scenario and channel classes step.cpp implements, over the ideal link, with at
    most two targets (a new class, a lossy or delayed link, or more targets run on 'torch')."""
    from ..channels import Centralized, Distributed, Oracle
    from ..scenarios import Debris, Muling

    ideal = link is None or not link.active
    return (scenario_cls in (Debris, Muling) and channel_cls in (Centralized, Distributed, Oracle) and ideal
            and n_targets <= 2)


def resolve(backend: str, device, supported: bool = True) -> str:
    """The backend an env on `device` will use: 'fused' or 'torch'."""
    if backend not in BACKENDS:
        raise ValueError(f"backend={backend!r} is invalid: must be one of {BACKENDS}")
    on_cpu = str(device).startswith("cpu")
    if backend == "fused":
        if not on_cpu:
            raise ValueError(f"backend='fused' runs on the CPU only, not on device={str(device)!r}; use 'torch' or 'auto'")
        if not supported:
            raise ValueError("backend='fused' implements only the built-in scenarios and channels over env.link's "
                             "ideal link (model 'ideal', delay 0), with env.n_targets <= 2; use 'torch' or 'auto'")
        load()
        return "fused"
    if backend == "auto" and on_cpu and supported:
        try:
            load()
            return "fused"
        except RuntimeError as e:
            warnings.warn(f"{e}; using the tensor step (backend='torch')", stacklevel=4)  # the caller of CPPOMDPEnv(...)
    return "torch"
