"""Env throughput benchmark: robot-slots per second through `EnvBase.step`, observations included.

For each backend (the fused C++ step and the tensor step), channel and B in --sizes, random actions
are stepped with `step_and_maybe_reset` (what a collector calls), --repeats windows of --seconds
each; the median window is reported, and the best. In the same run, the same dynamics run as a
plain per-environment Python loop (B single-grid envs stepped one after another, same backend)
and the ratio is reported. `--robots 2` steps a team (TeamEnv, tensor step; muling with two
targets a robot) and counts team slots. Writes JSON.

    python -m cppomdp_rl.bench.env_throughput --out bench_results/env_throughput.json
    python -m cppomdp_rl.bench.env_throughput --robots 2 --backends torch --out bench_results/team_throughput.json
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import torch

from ..envs import CPPOMDPEnv, EnvConfig, fused, make_env
from ..machine import cpu_name
from .timing import rate


def batched_rate(task: str, channel: str, B: int, seconds: float, device: str, backend: str = "auto",
                 robots: int = 1) -> float:
    targets = {"n_targets": 2 * robots} if task == "muling" else {}
    cfg = EnvConfig(task=task, channel=channel, n_robots=robots, **targets).validate()
    env = make_env(cfg, num_envs=B, device=device, seed=0, backend=backend)
    td, steps = env.reset(), 0
    actions = [env.full_action_spec.rand() for _ in range(8)]

    def step():
        nonlocal td, steps
        td.update(actions[steps % 8])
        _, td = env.step_and_maybe_reset(td)
        steps += 1

    sync = torch.cuda.synchronize if device.startswith("cuda") else (lambda: None)
    return rate(step, B, seconds, warmup=5, sync=sync)


def loop_rate(task: str, channel: str, B: int, seconds: float, backend: str = "auto") -> float:
    """The per-environment baseline: B separate one-grid envs, stepped in a Python loop."""
    n = min(B, 64)  # the per-env cost does not depend on B; 64 envs measure it
    envs = [CPPOMDPEnv(task=task, channel=channel, num_envs=1, seed=i, backend=backend) for i in range(n)]
    tds = [e.reset() for e in envs]

    def step():
        for i, e in enumerate(envs):
            tds[i].update(e.full_action_spec.rand())
            _, tds[i] = e.step_and_maybe_reset(tds[i])

    return rate(step, n, seconds)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="1,64,1024,4096")
    ap.add_argument("--channels", default="centralized,distributed,oracle")
    ap.add_argument("--task", default="muling")
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--repeats", type=int, default=3, help="windows per setting; the median is reported")
    ap.add_argument("--backends", default="fused,torch")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--robots", type=int, default=1, help="robots a grid (> 1: TeamEnv, tensor step, no loop baseline)")
    ap.add_argument("--out", default="bench_results/env_throughput.json")
    a = ap.parse_args(argv)
    sizes = [int(s) for s in a.sizes.split(",")]
    if a.seconds <= 0 or a.repeats < 1:
        raise ValueError(f"--seconds={a.seconds} and --repeats={a.repeats} must be > 0 and >= 1")
    for backend in a.backends.split(","):
        fused.resolve(backend, a.device)  # a bad name, or 'fused' off the CPU, fails before any work
        if a.robots > 1 and backend == "fused":
            raise ValueError(f"--backends {a.backends} with --robots {a.robots}: a team runs on the tensor step only")
    EnvConfig(n_robots=a.robots).validate()  # --robots out of range fails here too
    rows = []
    for backend in a.backends.split(","):
        for channel in a.channels.split(","):
            loop = loop_rate(a.task, channel, max(sizes), a.seconds, backend) if a.robots == 1 else None
            for B in sizes:
                rates = sorted(batched_rate(a.task, channel, B, a.seconds, a.device, backend, a.robots)
                               for _ in range(a.repeats))
                rate = rates[len(rates) // 2]
                rows.append({"backend": backend, "task": a.task, "channel": channel, "robots": a.robots, "B": B,
                             "robot_slots_per_s": rate, "robot_slots_per_s_best": rates[-1],
                             "loop_robot_slots_per_s": loop, "speedup_vs_loop": rate / loop if loop else None})
                versus = f"   loop {loop:9,.0f}   x{rate / loop:7.1f}" if loop else ""
                print(f"{backend:6s} {channel:12s} B={B:5d}  {rate:12,.0f} slots/s (best {rates[-1]:12,.0f}){versus}",
                      flush=True)
    result = {
        "benchmark": "env_throughput", "device": a.device, "machine": cpu_name(),
        "cpus": os.cpu_count(), "torch_threads": torch.get_num_threads(), "torch": torch.__version__, "rows": rows,
    }
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(result, indent=2))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
