"""What a result was measured on, recorded beside it: the same config trains to other figures and
timings on another CPU (docs/performance.md)."""

from __future__ import annotations

import ctypes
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


# glibc's malloc returns a freed block above its mmap threshold to the OS, and trims the heap's top
# once more than its trim threshold lies free there; the next allocation of that size faults fresh
# zeroed pages back in. A gradient step allocates and frees the same few-MB activations many times
# (a width-32 feature map of a 128-sample batch is 2.4 MB), and in a VM each fault is dear: profiled
# on the AMD EPYC VM, the ReLU after the robot's first convolution took 1.6 ms a call in the loop
# against 0.17 ms alone (docs/performance.md). glibc's own knobs (mallopt) keep that memory in the
# process; no library is needed for it, and the numbers computed are the same.
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # <malloc.h>
MMAP_THRESHOLD_MAX = 32 * 2**20  # glibc's ceiling on 64-bit (DEFAULT_MMAP_THRESHOLD_MAX)
TRIM_THRESHOLD = 2**31 - 1  # mallopt takes an int: trim only past 2 GiB free


def keep_freed_memory() -> bool:
    """Keeps freed memory in the process for reuse (blocks up to 32 MiB from the heap, the heap
    untrimmed below 2 GiB free), so that a training step stops faulting its activations' pages
    in anew. The process's resident memory then stays at its peak. True where it took effect
    (glibc); False elsewhere, where nothing changes."""
    try:
        mallopt = ctypes.CDLL(None).mallopt  # the process's own C library
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_MAX)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
