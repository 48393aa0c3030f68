"""Stable-Baselines3 `VecEnv` throughput against the native batched env, paired in one process.

The same world (task, channel, sender, B grids) stepped two ways with random robot actions:
`native`, the sender and `CPPOMDPEnv.step_and_maybe_reset` on tensordicts (what a TorchRL collector
calls), and `vec_env`, `CPPOMDPVecEnv.step` with numpy actions (what SB3 calls: numpy in and out,
the info dicts of the grids that ended). Windows of --seconds alternate between the two, --repeats
each; the median window of each is reported and the ratio of the medians. Writes JSON.

    python -m cppomdp_rl.bench.vec_env --out bench_results/vec_env.json
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import numpy as np
import torch

from ..envs import CPPOMDPEnv, EnvConfig
from ..interop.sb3_vec_env import CPPOMDPVecEnv
from ..interop.spaces import sender_factory
from ..machine import cpu_name
from .timing import rate

SETTINGS = ("muling:centralized:closest", "debris:distributed:aloha", "muling:oracle:silent")


def parse_setting(text: str) -> tuple[EnvConfig, str]:
    parts = text.split(":")
    if len(parts) != 3:
        raise ValueError(f"--settings entry {text!r} is invalid: write task:channel:sender, e.g. {SETTINGS[0]}")
    task, channel, sender = parts
    cfg = EnvConfig.from_kwargs(task=task, channel=channel)
    sender_factory(sender, cfg)  # an unknown or unfitting sender is refused before any work
    return cfg, sender


class Native:
    """The batched env and its sender on tensordicts, as a collector steps them."""

    def __init__(self, cfg: EnvConfig, sender: str, B: int):
        self.env = CPPOMDPEnv(cfg, num_envs=B, seed=0)
        self.sender = sender_factory(sender, cfg)(0)
        self.td = self.env.reset()
        self.actions = [torch.randint(4, (B,), generator=torch.Generator().manual_seed(i)) for i in range(8)]
        self.n = 0

    def step(self) -> None:
        with torch.no_grad():
            self.sender(self.td)
        self.td.set(("robot", "action"), self.actions[self.n % 8])
        _, self.td = self.env.step_and_maybe_reset(self.td)
        self.n += 1


class Vec:
    """The same world through SB3's VecEnv interface."""

    def __init__(self, cfg: EnvConfig, sender: str, B: int):
        self.venv = CPPOMDPVecEnv(num_envs=B, sender=sender, env_cfg=cfg)
        self.venv.reset()
        rng = np.random.default_rng(0)
        self.actions = [rng.integers(4, size=B) for _ in range(8)]
        self.n = 0

    def step(self) -> None:
        self.venv.step(self.actions[self.n % 8])
        self.n += 1


def window(face, B: int, seconds: float) -> float:
    """Robot slots per second over one window of at least `seconds` (after 3 warm-up steps)."""
    return rate(face.step, B, seconds, warmup=3)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--settings", default=",".join(SETTINGS), help="task:channel:sender, comma-separated")
    ap.add_argument("--sizes", default="1024")
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--repeats", type=int, default=5, help="windows per face, alternating; the median is reported")
    ap.add_argument("--out", default="bench_results/vec_env.json")
    a = ap.parse_args(argv)
    if a.seconds <= 0 or a.repeats < 1:
        raise ValueError(f"--seconds={a.seconds} and --repeats={a.repeats} must be > 0 and >= 1")
    settings = [parse_setting(s) for s in a.settings.split(",")]
    sizes = [int(s) for s in a.sizes.split(",")]
    if any(B < 1 for B in sizes):
        raise ValueError(f"--sizes {a.sizes} is invalid: every B must be >= 1")
    rows = []
    for (cfg, sender), text in zip(settings, a.settings.split(",")):
        for B in sizes:
            faces = {"native": Native(cfg, sender, B), "vec_env": Vec(cfg, sender, B)}
            rates = {name: [] for name in faces}
            for _ in range(a.repeats):  # alternating windows: the machine's noise falls on both
                for name, face in faces.items():
                    rates[name].append(window(face, B, a.seconds))
            median = {name: sorted(r)[len(r) // 2] for name, r in rates.items()}
            rows.append({"setting": text, "task": cfg.task, "channel": cfg.channel, "sender": sender, "B": B,
                         "native_slots_per_s": median["native"], "vec_env_slots_per_s": median["vec_env"],
                         "vec_env_fraction": median["vec_env"] / median["native"], "windows": rates})
            print(f"{text:28s} B={B:5d}  native {median['native']:11,.0f}  VecEnv {median['vec_env']:11,.0f} "
                  f"slots/s  ({median['vec_env'] / median['native']:.0%})", flush=True)
    result = {"benchmark": "vec_env", "machine": cpu_name(), "cpus": os.cpu_count(),
              "torch_threads": torch.get_num_threads(), "torch": torch.__version__, "seconds": a.seconds,
              "repeats": a.repeats, "rows": rows}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(result, indent=2))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
