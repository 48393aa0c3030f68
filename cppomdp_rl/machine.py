"""What a result was measured on, recorded beside it: the same config trains to other figures and
timings on another CPU (docs/performance.md)."""

from __future__ import annotations

import platform
from pathlib import Path


def cpu_name() -> str:
    """The processor's model name (Linux: /proc/cpuinfo), else what `platform` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


# CPU flags of a native bf16 dot product (AVX-512 BF16: Zen 4, Cooper Lake on; AMX: Sapphire Rapids
# on). Without them torch emulates bf16 and a Q-network step runs ~4x slower than in fp32
# (docs/performance.md), so `precision=auto` picks fp32 there.
BF16_FLAGS = ("avx512_bf16", "amx_bf16")


def cpu_flags() -> set[str]:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def native_bf16(device: str = "cpu") -> bool:
    """Whether `device` computes bf16 natively: the CPU's flags, or CUDA's own answer."""
    if device.startswith("cuda"):
        import torch

        return torch.cuda.is_available() and torch.cuda.is_bf16_supported()
    return bool(cpu_flags() & set(BF16_FLAGS))


def resolve_precision(precision: str, device: str = "cpu") -> str:
    """`auto` → "bf16" where the device has native bf16, else "fp32"; other values as they are."""
    if precision != "auto":
        return precision
    return "bf16" if native_bf16(device) else "fp32"
