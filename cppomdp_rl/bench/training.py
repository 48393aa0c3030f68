"""Training-loop benchmark: env slots/s in a robot and a sensor phase, gradient updates/s, and the
network-only ceiling (the same forward and backward passes on random data: no env, no buffer,
no logging) measured in the same run, interleaved with the loop's batches (a ceiling batch after
every --ceiling-every loop batches) so that both are timed on the same machine state. Writes JSON.

    python -m cppomdp_rl.bench.training --out bench_results/training.json

The learners default to budget=laptop's (`+study=reproduce`): width 32, 8 gradient steps per batch
for the robot and 16 for the sensors; --width / --robot-upb / --sensor-upb change them.
--sensor-num-envs / --sensor-frames-per-env mirror budget.sensor_num_envs / sensor_frames_per_env.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from dataclasses import replace
from pathlib import Path

import torch
from tensordict.nn import TensorDictSequential
from torch.utils._python_dispatch import TorchDispatchMode
from torch.utils.flop_counter import flop_registry
from torchrl.collectors import Collector

from ..config import BudgetConfig
from ..config.strategies import PAPER_STRATEGIES
from ..envs import CPPOMDPEnv, EnvConfig, fused
from ..envs.channels import CHANNELS
from ..envs.sensor_decision_env import SensorDecisionEnv
from ..learners import make_learner
from ..learners.dqn import DQNConfig, DQNLearner
from ..machine import cpu_name, keep_freed_memory, native_bf16, resolve_precision
from ..senders.base import CommSlotsOnly
from .timing import rate


def learners(env_cfg: EnvConfig, width: int, upb: dict, dqn: dict | None = None,
             precision: str = "fp32", compile: bool = False) -> tuple[DQNLearner, DQNLearner]:
    """Robot and sensor learners; `dqn` (group → DQNConfig) replaces the width / upb defaults."""
    torch.manual_seed(0)
    dqn = dqn or {g: DQNConfig(width=width, updates_per_batch=upb[g]) for g in ("robot", "sensors")}
    return tuple(make_learner(g, replace(dqn[g], warmup=0), env_cfg, precision=precision, compile=compile)
                 for g in ("robot", "sensors"))


class LoopBatches:
    """The training loop of one phase, a collector batch at a time: collect, add, update."""

    def __init__(self, env_cfg: EnvConfig, group: str, num_envs: int, frames_per_env: int, width: int, upb: dict,
                 backend: str = "auto", dqn: dict | None = None, precision: str = "fp32", warmup_batches: int = 3,
                 compile: bool = False):
        robot, sensors = learners(env_cfg, width, upb, dqn, precision, compile)
        env = CPPOMDPEnv(env_cfg, num_envs=num_envs, seed=0, backend=backend)
        if group == "robot":
            self.env, policy, self.learner = env, TensorDictSequential(robot.explore, CommSlotsOnly(sensors.greedy)), robot
        else:
            self.env = SensorDecisionEnv(env, robot.greedy, credit=sensors.cfg.credit)
            policy, self.learner = sensors.explore, sensors
        self.group = group
        self.collector = Collector(self.env, policy, frames_per_batch=num_envs * frames_per_env, total_frames=-1,
                                   auto_register_policy_transforms=False)
        self.it, self.frames, self.episodes = iter(self.collector), 0, 0
        for _ in range(warmup_batches):  # warm-up, and enough data for a batch
            self()
        self.frames, self.episodes, self.slots0, self.steps0 = 0, 0, self.slots(), self.learner.grad_steps

    def slots(self) -> int:
        return self.env.slots if self.group == "sensors" else 0

    def __call__(self):
        b = next(self.it)
        self.frames += b.numel()
        self.episodes += int(b.get(("next", "done")).sum())
        self.learner.add(b)
        self.learner.update()

    def stats(self, seconds: float, batches: int) -> dict:
        self.collector.shutdown()
        slots = (self.slots() - self.slots0) if self.group == "sensors" else self.frames
        cfg = self.learner.cfg
        updates_per_s = (self.learner.grad_steps - self.steps0) / seconds
        return {"seconds": seconds, "env_slots_per_s": slots / seconds, "decisions_per_s": self.frames / seconds,
                "episodes_per_s": self.episodes / seconds, "grad_updates_per_s": updates_per_s,
                "grad_samples_per_s": updates_per_s * cfg.batch_size, "batches": batches,
                "updates_per_batch": cfg.updates_per_batch, "batch_size": cfg.batch_size, "width": cfg.width}


def ceiling_batch(env_cfg: EnvConfig, group: str, num_envs: int, frames_per_env: int, width: int, upb: dict,
                  dqn: dict | None = None, precision: str = "fp32", compile: bool = False, warm: bool = True):
    """One collector batch of the networks alone (acting forwards + the DQN updates), as a callable."""
    robot, sensors = learners(env_cfg, width, upb, dqn, precision, compile)
    dqn = robot.cfg if group == "robot" else sensors.cfg
    N, G = env_cfg.N, env_cfg.n_sensors
    rnet, snet = robot.greedy[0].module, sensors.greedy[0].module
    learner_net = rnet if group == "robot" else snet
    obs_r = torch.randint(0, 4, (num_envs, 4, N, N), dtype=torch.uint8)
    obs_s = torch.randint(0, 4, (num_envs, G, 5, N, N), dtype=torch.uint8)
    train_obs = (torch.randint(0, 4, (dqn.batch_size, 4, N, N), dtype=torch.uint8) if group == "robot"
                 else torch.randint(0, 4, (dqn.batch_size, G, 5, N, N), dtype=torch.uint8))
    opt = torch.optim.Adam(learner_net.parameters(), lr=1e-4, foreach=True)

    def one_batch():
        with torch.no_grad():
            for _ in range(frames_per_env):
                if group == "robot":
                    rnet(obs_r)
                    snet(obs_s[: max(1, num_envs // env_cfg.K_p)])  # the frozen sender, on comm-slot grids
                else:
                    for _ in range(env_cfg.K_p):
                        rnet(obs_r)
                    snet(obs_s)
        for _ in range(dqn.updates_per_batch):
            q = learner_net(train_obs)
            with torch.no_grad():
                target = learner_net(train_obs).amax(-1)  # the target network's forward
            loss = (q.amax(-1) - target).pow(2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()

    if warm:
        one_batch()  # warm-up (and, compiled, the compilation)
    return one_batch


def batch_flops(env_cfg: EnvConfig, group: str, num_envs: int, frames_per_env: int, dqn: dict) -> int:
    """The floating-point operations of one collector batch's networks (acting forwards, the loss's
    online and target forwards, backward), counted by torch.utils.flop_counter on the eager fp32
    ceiling batch: the work the loop must do, whatever precision or compilation runs it."""
    one_batch = ceiling_batch(env_cfg, group, num_envs, frames_per_env, 0, {}, dqn, warm=False)
    with FlopCount() as counter:
        one_batch()
    return counter.flops


class FlopCount(TorchDispatchMode):
    """torch.utils.flop_counter's per-op formulas (convolutions, matmuls and their backward), summed.

    FlopCounterMode itself also tracks modules, and its tracker fails on the multi-agent networks'
    TensorDict parameters (it tests them for truth); this counts the same formulas without it."""

    def __init__(self):
        super().__init__()
        self.flops = 0

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        kwargs = kwargs or {}
        out = func(*args, **kwargs)
        formula = flop_registry.get(func._overloadpacket)
        if formula is not None:
            self.flops += formula(*args, **kwargs, out_val=out)
        return out


def gemm_peak(dtype: torch.dtype, n: int = 1024, seconds: float = 0.5) -> float:
    """GFLOP/s of an n×n matmul in `dtype` on this thread count: the roofline's compute peak."""
    a, b = torch.randn(n, n).to(dtype), torch.randn(n, n).to(dtype)
    return rate(lambda: a @ b, 2 * n**3 / 1e9, seconds, warmup=1)


def roofline() -> dict:
    """The GEMM peaks the loop is measured against, fp32 and bf16, in this process."""
    return {"fp32_gemm_gflops": gemm_peak(torch.float32), "bf16_gemm_gflops": gemm_peak(torch.bfloat16),
            "native_bf16": native_bf16("cpu")}


def with_roofline(row: dict, flops: int, peaks: dict, precision: str) -> dict:
    """Adds the loop's achieved GFLOP/s (the batch's network FLOPs over its wall time) and its
    fraction of the GEMM peak of the precision it ran in."""
    achieved = flops / row["loop_s_per_batch"] / 1e9
    peak = peaks["bf16_gemm_gflops" if precision == "bf16" else "fp32_gemm_gflops"]
    row.update(network_gflop_per_batch=flops / 1e9, achieved_gflops=achieved, fraction_of_peak=achieved / peak,
               precision=precision)
    return row


def interleaved(loop: LoopBatches, ceiling, batches: int, every: int) -> tuple[float, float, int]:
    """Loop batches with a ceiling batch after every `every`-th, so that both see the same machine
    (this VM's speed drifts by up to 2x within minutes): (loop seconds, ceiling s/batch, ceiling batches)."""
    t_loop = t_ceil = 0.0
    n_ceil = 0
    for i in range(batches):
        t = time.perf_counter()
        loop()
        t_loop += time.perf_counter() - t
        if i % every == 0:
            t = time.perf_counter()
            ceiling()
            t_ceil += time.perf_counter() - t
            n_ceil += 1
    return t_loop, t_ceil / n_ceil, n_ceil


def measured_row(loop: LoopBatches, ceiling, batches: int, every: int, **extra) -> dict:
    """One benchmark row: the loop's rates and its fraction of the interleaved network ceiling."""
    t_loop, c, n_ceil = interleaved(loop, ceiling, batches, every)
    r = loop.stats(t_loop, batches)
    r.update(**extra, network_only_s_per_batch=c, network_only_batches=n_ceil, loop_s_per_batch=t_loop / batches,
             fraction_of_ceiling=c / (t_loop / batches))
    return r


def write(out: dict, path: str) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(out, indent=2))
    print(f"wrote {path}")


CONF = Path(__file__).resolve().parents[2] / "conf"
PHASE_TYPES = {  # phase type → (experiment whose config it runs, learning group)
    "robot phase": ("cjcc", "robot"), "CJCC sensor phase": ("cjcc", "sensors"), "DJCC sensor phase": ("djcc", "sensors"),
}


def budget_config(budget: str, strategy: str, task: str, precision: str = ""):
    """The validated TrainConfig of `+experiment=<strategy>_<task> budget=<budget>`: the bench runs
    the learners, collector shape, replay ratio, precision and compilation a real run of that
    budget would (`precision`, if given, replaces the budget's). `budget` may carry overrides after
    commas: `paper_fast,robot.batch_size=128,robot.updates_per_batch=32`."""
    budget, *extra = budget.split(",")
    from hydra import compose, initialize_config_dir

    from ..studies.config import register_configs, to_dataclass

    register_configs()
    overrides = [f"+experiment={strategy}_{task}", f"budget={budget}", *extra] + ([f"precision={precision}"] if precision else [])
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = to_dataclass(compose("config", overrides=overrides))
    cfg.precision = resolve_precision(cfg.precision, cfg.device)
    return cfg


def phase_loop(cfg, group: str, backend: str, warmup_batches: int = 2) -> tuple["LoopBatches", object, int]:
    """A phase type's loop, its interleaved ceiling and its network FLOPs per batch, at `cfg`'s settings."""
    num_envs, frames_per_env = cfg.budget.collector_shape(group)
    dqn = {"robot": cfg.robot, "sensors": cfg.sensors}
    loop = LoopBatches(cfg.env, group, num_envs, frames_per_env, 0, {}, backend, dqn, cfg.precision,
                       warmup_batches=warmup_batches, compile=cfg.compile)
    ceiling = ceiling_batch(cfg.env, group, num_envs, frames_per_env, 0, {}, dqn, cfg.precision, cfg.compile)
    return loop, ceiling, batch_flops(cfg.env, group, num_envs, frames_per_env, dqn)


def budget_rows(budget: str, task: str, batches: int, every: int, backend: str, precision: str) -> tuple[list, dict]:
    """One row per phase type (learning on, the budget's settings), and the projected wall time of a
    whole run of each strategy: Σ over its phases of episodes × K slots / the measured robot slots
    per second. An episode lasts at most K slots, so this is an upper bound (a trained robot's
    episodes are shorter); a run's own results.json records its real wall time per phase."""
    rows, rate, peaks = [], {}, roofline()
    for name, (strategy, group) in PHASE_TYPES.items():
        cfg = budget_config(budget, strategy, task, precision)
        loop, ceiling, flops = phase_loop(cfg, group, backend)
        num_envs, frames_per_env = cfg.budget.collector_shape(group)
        r = measured_row(loop, ceiling, batches, every, phase_type=name, group=group, channel=cfg.env.channel,
                         num_envs=num_envs, frames_per_env=frames_per_env, compile=cfg.compile)
        r["robot_slots_per_s"] = r["env_slots_per_s"]
        rows.append(with_roofline(r, flops, peaks, cfg.precision))
        rate[name] = r["robot_slots_per_s"] / cfg.env.K  # episodes/s if every episode ran to K
        print(f"{name:18s}: {r['robot_slots_per_s']:9,.0f} robot slots/s {r['episodes_per_s']:7.1f} episodes/s  "
              f"{r['fraction_of_ceiling']:.0%} of the network-only ceiling, {r['achieved_gflops']:.1f} GFLOP/s "
              f"({r['fraction_of_peak']:.0%} of the {cfg.precision} GEMM peak)", flush=True)
    from ..training.rounds import phases_of

    projected = {}
    for strategy in PAPER_STRATEGIES:  # Table II's settings
        cfg = budget_config(budget, strategy, task, precision)
        sensor_type = "DJCC sensor phase" if CHANNELS[cfg.env.channel].collides else "CJCC sensor phase"
        phases = phases_of(cfg)
        seconds = sum(p.episodes / rate["robot phase" if p.group == "robot" else sensor_type] for p in phases)
        projected[strategy] = {"minutes": seconds / 60, "episodes": sum(p.episodes for p in phases)}
        print(f"projected {strategy}_{task} at budget={budget}: {seconds / 60:6.1f} min (upper bound)", flush=True)
    return rows, projected, peaks


def compare_rows(base: str, new: str, task: str, batches: int, backend: str) -> tuple[list, dict]:
    """Each phase type at budget `base` and at budget `new`, paired: the two loops alternate batch by
    batch in this process (base, new, base, ...), so both see the same minutes of the machine. A row
    per phase type with both budgets' rates and their ratios, new over base."""
    rows, peaks = [], roofline()
    for name, (strategy, group) in PHASE_TYPES.items():
        arms = {}
        for which, budget in (("base", base), ("new", new)):
            cfg = budget_config(budget, strategy, task)
            loop, _, flops = phase_loop(cfg, group, backend)
            arms[which] = (cfg, loop, flops)
        seconds = {"base": 0.0, "new": 0.0}
        for _ in range(batches):
            for which in ("base", "new"):
                t = time.perf_counter()
                arms[which][1]()
                seconds[which] += time.perf_counter() - t
        row = {"phase_type": name, "group": group}
        for which, (cfg, loop, flops) in arms.items():
            r = loop.stats(seconds[which], batches)
            r.update(loop_s_per_batch=seconds[which] / batches, settings=base if which == "base" else new,
                     compile=cfg.compile)
            row[which] = with_roofline(r, flops, peaks, cfg.precision)
        for key in ("env_slots_per_s", "grad_samples_per_s", "achieved_gflops"):
            row[f"ratio_{key}"] = row["new"][key] / row["base"][key]
        rows.append(row)
        print(f"{name:18s}: {row['base']['env_slots_per_s']:9,.0f} -> {row['new']['env_slots_per_s']:9,.0f} slots/s "
              f"({row['ratio_env_slots_per_s']:.2f}x), gradient samples/s {row['base']['grad_samples_per_s']:8,.0f} -> "
              f"{row['new']['grad_samples_per_s']:8,.0f} ({row['ratio_grad_samples_per_s']:.2f}x); "
              f"{row['base']['fraction_of_peak']:.0%} -> {row['new']['fraction_of_peak']:.0%} of the GEMM peak", flush=True)
    return rows, peaks


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--task", default="muling")
    ap.add_argument("--channel", default="centralized")
    ap.add_argument("--batches", type=int, default=40)
    ap.add_argument("--num-envs", type=int, default=32)
    ap.add_argument("--frames-per-env", type=int, default=8)
    ap.add_argument("--width", type=int, default=32)
    ap.add_argument("--robot-upb", type=int, default=8)
    ap.add_argument("--sensor-upb", type=int, default=16)
    ap.add_argument("--sensor-num-envs", type=int, default=0, help="grids in the sensor phase (0: --num-envs)")
    ap.add_argument("--sensor-frames-per-env", type=int, default=0, help="decisions per grid and batch (0: --frames-per-env)")
    ap.add_argument("--env-backend", default="auto", help="the simulator's step: auto, fused or torch")
    ap.add_argument("--ceiling-every", type=int, default=4, help="a network-only batch after every k-th loop batch")
    ap.add_argument("--out", default="bench_results/training.json")
    ap.add_argument("--budget", default="", help="bench a budget's own settings (e.g. paper): one row per phase "
                    "type and the projected wall time of each strategy; the width/upb/shape flags are then unused")
    ap.add_argument("--precision", default="", help="fp32, bf16 or auto (with --budget; default: the budget's own)")
    ap.add_argument("--compare", nargs=2, metavar=("BASE", "NEW"), default=None,
                    help="two budgets' loops, paired batch by batch in this run, e.g. --compare paper paper_fast")
    ap.add_argument("--malloc", choices=("keep", "default"), default="keep",
                    help="keep: glibc keeps freed memory, as training does (machine.keep_freed_memory); default: glibc's own")
    a = ap.parse_args(argv)
    keeps_freed = keep_freed_memory() if a.malloc == "keep" else False
    env_cfg = EnvConfig(task=a.task, channel=a.channel).validate()
    fused.resolve(a.env_backend, "cpu")  # a bad name fails before any work
    if a.batches < 1 or a.ceiling_every < 1:
        raise ValueError(f"--batches={a.batches} and --ceiling-every={a.ceiling_every} must be >= 1")
    meta = {"env_backend": a.env_backend, "torch_threads": torch.get_num_threads(),
            "machine": cpu_name(), "cpus": os.cpu_count(), "torch": torch.__version__,
            "malloc_keeps_freed": keeps_freed}
    if a.compare:
        rows, peaks = compare_rows(*a.compare, a.task, a.batches, a.env_backend)
        write({"benchmark": "training", "compare": a.compare, "task": a.task, **meta, "roofline": peaks,
               "rows": rows, "note": "base and new alternate batch by batch in one process"}, a.out)
        return
    if a.budget:
        rows, projected, peaks = budget_rows(a.budget, a.task, a.batches, a.ceiling_every, a.env_backend, a.precision)
        out = {"benchmark": "training", "budget": a.budget, "task": a.task, "precision": a.precision or "budget's",
               **meta, "roofline": peaks, "rows": rows, "projected_run_minutes": projected,
               "note": "untrained agents: episodes near K slots, so the projection is an upper bound"}
        write(out, a.out)
        return
    upb = {"robot": a.robot_upb, "sensors": a.sensor_upb}
    rows = []
    budget = BudgetConfig(num_envs=a.num_envs, frames_per_env=a.frames_per_env, sensor_num_envs=a.sensor_num_envs,
                          sensor_frames_per_env=a.sensor_frames_per_env)
    for group in ("robot", "sensors"):
        num_envs, frames_per_env = budget.collector_shape(group)
        loop = LoopBatches(env_cfg, group, num_envs, frames_per_env, a.width, upb, a.env_backend)
        ceiling = ceiling_batch(env_cfg, group, num_envs, frames_per_env, a.width, upb)
        r = measured_row(loop, ceiling, a.batches, a.ceiling_every, group=group, num_envs=num_envs,
                         frames_per_env=frames_per_env)
        c = r["network_only_s_per_batch"]
        rows.append(r)
        print(f"{group:8s} phase: {r['env_slots_per_s']:9,.0f} env slots/s  {r['grad_updates_per_s']:6.1f} updates/s  "
              f"loop {r['loop_s_per_batch'] * 1e3:6.1f} ms/batch, networks alone {c * 1e3:6.1f} ms/batch "
              f"-> {r['fraction_of_ceiling']:.0%} of the ceiling", flush=True)
    out = {"benchmark": "training", "task": a.task, "channel": a.channel, "num_envs": a.num_envs,
           "frames_per_env": a.frames_per_env, "env_backend": a.env_backend, "torch_threads": torch.get_num_threads(),
           "machine": cpu_name(), "torch": torch.__version__, "rows": rows}
    write(out, a.out)


if __name__ == "__main__":
    main()
