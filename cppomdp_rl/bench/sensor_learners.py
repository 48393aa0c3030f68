"""What the sensor group's learner and credit cost: a DJCC sensor phase at a budget's settings, one
collector batch of each variant in turn (so that all see the same machine state), per batch and
per sensor episode. Writes JSON.

    python -m cppomdp_rl.bench.sensor_learners --out bench_results/sensor_learners.json

Variants: independent buoys on SPEC's window reward (the paper), the difference credit (one
re-simulated window per transmitting buoy), VDN and QMIX (a mixed joint value on the team reward).
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace

import torch

from ..machine import cpu_name
from .training import LoopBatches, budget_config, write

VARIANTS = {"independent/window": {}, "independent/difference": {"credit": "difference"},
            "vdn/window": {"learner": "vdn"}, "qmix/window": {"learner": "qmix"}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--task", default="debris")
    ap.add_argument("--budget", default="laptop")
    ap.add_argument("--batches", type=int, default=12, help="timed batches per variant")
    ap.add_argument("--out", default="bench_results/sensor_learners.json")
    a = ap.parse_args(argv)
    if a.batches < 1:
        raise ValueError(f"--batches={a.batches} must be >= 1")
    cfg = budget_config(a.budget, "djcc", a.task, "fp32")
    num_envs, frames_per_env = cfg.budget.collector_shape("sensors")
    loops = {}
    for name, change in VARIANTS.items():
        dqn = {"robot": cfg.robot, "sensors": replace(cfg.sensors, **change)}
        loops[name] = LoopBatches(cfg.env, "sensors", num_envs, frames_per_env, 0, {}, dqn=dqn, warmup_batches=2)
    seconds = dict.fromkeys(loops, 0.0)
    for _ in range(a.batches):
        for name, loop in loops.items():
            t = time.perf_counter()
            loop()
            seconds[name] += time.perf_counter() - t
    rows = []
    for name, loop in loops.items():
        r = loop.stats(seconds[name], a.batches)
        r.update(variant=name, loop_s_per_batch=seconds[name] / a.batches,
                 ms_per_sensor_episode=1e3 * seconds[name] / max(loop.episodes, 1))
        rows.append(r)
        print(f"{name:24s}: {r['loop_s_per_batch']:6.2f} s/batch  {r['ms_per_sensor_episode']:7.1f} ms per sensor "
              f"episode  ({loop.episodes} episodes)", flush=True)
    write({"benchmark": "sensor_learners", "budget": a.budget, "task": a.task, "num_envs": num_envs,
           "frames_per_env": frames_per_env, "updates_per_batch": cfg.sensors.updates_per_batch,
           "torch_threads": torch.get_num_threads(), "machine": cpu_name(),
           "cpus": os.cpu_count(), "torch": torch.__version__, "rows": rows}, a.out)


if __name__ == "__main__":
    main()
