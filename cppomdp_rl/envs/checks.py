"""The range check every float key of every config uses."""

from __future__ import annotations

import math


def finite_in(x, lo: float, hi: float, open_lo: bool = False) -> bool:
    """x is a real number (not a bool), finite and in [lo, hi] ((lo, hi] with open_lo): NaN, inf
    and overflowing values fail every float key's check, not only the ones a comparison catches."""
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return False
    return (lo < x if open_lo else lo <= x) and x <= hi


__all__ = ["finite_in"]
