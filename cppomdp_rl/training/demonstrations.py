"""The planner's demonstrations for a robot learner with `demo_planner` (DQfD; learners/dqn.py).

At the start of a robot phase the planner plays the robot's part with the phase's sender, on grids
seeded apart from every training chunk and test grid, until `demo_episodes` episodes have ended;
its transitions fill the learner's demonstration buffer, which the phase then never overwrites, and
`demo_pretrain_steps` gradient steps on them alone follow (DQfD's pre-training).
Collected with TorchRL's Collector, as the phase's own batches are.
"""

from __future__ import annotations

import time

import torch
from tensordict.nn import TensorDictSequential
from torchrl.collectors import Collector

from ..envs import CPPOMDPEnv
from ..planners import PLANNERS


def demonstration_seed(seed: int, phase: int) -> int:
    """Apart from trainer.chunk_seed's (seed·1 000 003 + phase·10 007 + chunk) and the test grids'."""
    return (seed * 1_000_003 + phase * 10_007 + 5_003) % (2**31) + 1


def capacity(cfg) -> int:
    """Rows a phase's demonstrations may need: until the last batch fewer than demo_episodes episodes
    have ended (at most K slots each) and each grid holds one unfinished episode (< K slots); the
    last batch adds frames_per_env slots per grid."""
    num_envs, frames_per_env = cfg.budget.collector_shape("robot")
    return cfg.robot.demo_episodes * cfg.env.K + num_envs * (cfg.env.K + frames_per_env)


def collect(cfg, learner, sender_for, phase, record: dict) -> int:
    """Fills `learner.demos` with `learner.cfg.demo_episodes` planner episodes of `phase`; returns
    the episodes played (whole batches: a few more than asked) and records them in `record`."""
    b, c = cfg.budget, learner.cfg
    seed = demonstration_seed(cfg.seed, phase.index)
    num_envs, frames_per_env = b.collector_shape("robot")
    env = CPPOMDPEnv(cfg.env, num_envs=num_envs, device=learner.device, seed=seed, backend=cfg.env_backend)
    policy = TensorDictSequential(PLANNERS[c.demo_planner](env), sender_for(phase, seed))
    collector = Collector(env, policy, frames_per_batch=num_envs * frames_per_env, total_frames=-1,
                          device=learner.device, auto_register_policy_transforms=False,
                          trust_policy=True)  # a planner has no parameters to place
    learner.demos.empty()
    episodes, t0 = 0, time.perf_counter()
    try:
        with torch.no_grad():
            for batch in collector:
                learner.add_demonstrations(batch)
                episodes += int(batch.get(("next", "done")).sum())
                if episodes >= c.demo_episodes:
                    break
    finally:
        collector.shutdown()
    loss = learner.pretrain(c.demo_pretrain_steps)  # DQfD's pre-training, before the phase plays
    record.update(demo_episodes=episodes, demo_transitions=len(learner.demos), demo_pretrain_steps=c.demo_pretrain_steps,
                  demo_pretrain_loss=loss, demo_wall_s=time.perf_counter() - t0)
    return episodes


__all__ = ["collect", "demonstration_seed"]
