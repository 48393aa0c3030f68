"""Training-loop benchmark: env slots/s in a robot and a sensor phase, gradient updates/s, and the
network-only ceiling (the same forward and backward passes on random data: no env, no buffer,
no logging) measured in the same run, interleaved with the loop's batches (a ceiling batch after
every --ceiling-every loop batches) so that both are timed on the same machine state. Writes JSON.

    python -m cppomdp_rl.bench.training --out bench_results/training.json

The learners default to budget=laptop's (`make reproduce`): width 32, 8 gradient steps per batch
for the robot and 16 for the sensors; --width / --robot-upb / --sensor-upb change them.
--sensor-num-envs / --sensor-frames-per-env mirror budget.sensor_num_envs / sensor_frames_per_env.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import torch
from tensordict.nn import TensorDictSequential
from torchrl.collectors import Collector

from ..config import BudgetConfig
from ..envs import CPPOMDPEnv, EnvConfig, fused
from ..envs.sensor_decision_env import SensorDecisionEnv
from ..learners.dqn import DQNConfig, DQNLearner
from ..senders.base import CommSlotsOnly


def learners(env_cfg: EnvConfig, width: int, upb: dict) -> tuple[DQNLearner, DQNLearner]:
    torch.manual_seed(0)
    return tuple(DQNLearner(g, DQNConfig(warmup=0, width=width, updates_per_batch=upb[g]), env_cfg)
                 for g in ("robot", "sensors"))


class LoopBatches:
    """The training loop of one phase, a collector batch at a time: collect, add, update."""

    def __init__(self, env_cfg: EnvConfig, group: str, num_envs: int, frames_per_env: int, width: int, upb: dict,
                 backend: str = "auto"):
        robot, sensors = learners(env_cfg, width, upb)
        env = CPPOMDPEnv(env_cfg, num_envs=num_envs, seed=0, backend=backend)
        if group == "robot":
            self.env, policy, self.learner = env, TensorDictSequential(robot.explore, CommSlotsOnly(sensors.greedy)), robot
        else:
            self.env, policy, self.learner = SensorDecisionEnv(env, robot.greedy), sensors.explore, sensors
        self.group = group
        self.collector = Collector(self.env, policy, frames_per_batch=num_envs * frames_per_env, total_frames=-1,
                                   auto_register_policy_transforms=False)
        self.it, self.frames = iter(self.collector), 0
        for _ in range(3):  # warm-up, and enough data for a batch
            self()
        self.frames, self.slots0, self.steps0 = 0, self.slots(), self.learner.grad_steps

    def slots(self) -> int:
        return self.env.slots if self.group == "sensors" else 0

    def __call__(self):
        b = next(self.it)
        self.frames += b.numel()
        self.learner.add(b)
        self.learner.update()

    def stats(self, seconds: float, batches: int) -> dict:
        self.collector.shutdown()
        slots = (self.slots() - self.slots0) if self.group == "sensors" else self.frames
        cfg = self.learner.cfg
        return {"seconds": seconds, "env_slots_per_s": slots / seconds, "decisions_per_s": self.frames / seconds,
                "grad_updates_per_s": (self.learner.grad_steps - self.steps0) / seconds, "batches": batches,
                "updates_per_batch": cfg.updates_per_batch, "batch_size": cfg.batch_size, "width": cfg.width}


def ceiling_batch(env_cfg: EnvConfig, group: str, num_envs: int, frames_per_env: int, width: int, upb: dict):
    """One collector batch of the networks alone (acting forwards + the DQN updates), as a callable."""
    robot, sensors = learners(env_cfg, width, upb)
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

    one_batch()  # warm-up
    return one_batch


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
    a = ap.parse_args(argv)
    env_cfg = EnvConfig(task=a.task, channel=a.channel).validate()
    fused.resolve(a.env_backend, "cpu")  # a bad name fails before any work
    if a.batches < 1 or a.ceiling_every < 1:
        raise ValueError(f"--batches={a.batches} and --ceiling-every={a.ceiling_every} must be >= 1")
    upb = {"robot": a.robot_upb, "sensors": a.sensor_upb}
    rows = []
    budget = BudgetConfig(num_envs=a.num_envs, frames_per_env=a.frames_per_env, sensor_num_envs=a.sensor_num_envs,
                          sensor_frames_per_env=a.sensor_frames_per_env)
    for group in ("robot", "sensors"):
        num_envs, frames_per_env = budget.collector_shape(group)
        loop = LoopBatches(env_cfg, group, num_envs, frames_per_env, a.width, upb, a.env_backend)
        ceiling = ceiling_batch(env_cfg, group, num_envs, frames_per_env, a.width, upb)
        t_loop, c, n_ceil = interleaved(loop, ceiling, a.batches, a.ceiling_every)
        r = loop.stats(t_loop, a.batches)
        r.update(group=group, num_envs=num_envs, frames_per_env=frames_per_env, network_only_s_per_batch=c,
                 network_only_batches=n_ceil, loop_s_per_batch=t_loop / a.batches,
                 fraction_of_ceiling=c / (t_loop / a.batches))
        rows.append(r)
        print(f"{group:8s} phase: {r['env_slots_per_s']:9,.0f} env slots/s  {r['grad_updates_per_s']:6.1f} updates/s  "
              f"loop {r['loop_s_per_batch'] * 1e3:6.1f} ms/batch, networks alone {c * 1e3:6.1f} ms/batch "
              f"-> {r['fraction_of_ceiling']:.0%} of the ceiling", flush=True)
    out = {"benchmark": "training", "task": a.task, "channel": a.channel, "num_envs": a.num_envs,
           "frames_per_env": a.frames_per_env, "env_backend": a.env_backend, "torch_threads": torch.get_num_threads(),
           "machine": platform.processor() or platform.machine(), "torch": torch.__version__, "rows": rows}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(out, indent=2))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
