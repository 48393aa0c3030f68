"""The range check every float key of every config uses, and the envs' action check."""

from __future__ import annotations

import math

import torch


def finite_in(x, lo: float, hi: float, open_lo: bool = False) -> bool:
    """x is a real number (not a bool), finite and in [lo, hi] ((lo, hi] with open_lo): NaN, inf
    and overflowing values fail every float key's check, not only the ones a comparison catches."""
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return False
    return (lo < x if open_lo else lo <= x) and x <= hi


def check_action(key: tuple[str, str], action, shape: tuple[int, ...], n: int) -> torch.Tensor:
    """`action` of `key` as a long tensor of `shape` with values in [0, n), or a ValueError naming the
    key: what both envs check before a step changes anything (the tensor step would take -1 as the
    last move or block, the distributed channel any value but 1 as silence)."""
    if not isinstance(action, torch.Tensor):
        raise ValueError(f"{key} is missing or not a tensor: got {type(action).__name__}")
    if action.dtype.is_floating_point or action.dtype.is_complex or action.dtype == torch.bool:
        raise ValueError(f"{key} has dtype {action.dtype}: must be an integer tensor of action indices")
    if tuple(action.shape) != shape:
        raise ValueError(f"{key} has shape {tuple(action.shape)}: must be {shape}")
    action = action.long()
    lo, hi = torch.stack(list(torch.aminmax(action))).tolist()  # one device sync
    if lo < 0 or hi >= n:
        raise ValueError(f"{key}={lo if lo < 0 else hi} is out of range: must be in [0, {n})")
    return action


__all__ = ["check_action", "finite_in"]
