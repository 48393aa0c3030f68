"""The benchmarks' one timing window."""

from __future__ import annotations

import time
from typing import Callable


def rate(step: Callable[[], None], per_step: float, seconds: float, warmup: int = 0,
         sync: Callable[[], None] = lambda: None) -> float:
    """`per_step` units a second of `step()` over one window of at least `seconds` and one step,
    after `warmup` untimed steps; `sync` (e.g. torch.cuda.synchronize) waits for queued device work
    at both edges of the window."""
    for _ in range(warmup):
        step()
    sync()
    steps, t0 = 0, time.perf_counter()
    while steps == 0 or time.perf_counter() - t0 < seconds:
        step()
        steps += 1
    sync()
    return per_step * steps / (time.perf_counter() - t0)
