"""Why a trained DJCC run's buoys transmit or stay silent: Q(transmit) - Q(silent) at communication slots.

    python experiments/sender_q_gap.py experiments/results/reproduce/djcc_debris_s0 [--envs 256] [--slots 200]

Plays the run's greedy robot and buoys on fresh grids (seed --seed) and, at every communication
slot, reads each buoy's two action values from its Q-network: the gap's distribution over
decisions and buoys, per buoy, and how often transmitting is preferred (the greedy buoy transmits
exactly when the gap is > 0). docs/findings.md, "Why do DJCC's buoys stay silent, and what makes them talk?".
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import torch
from tensordict.nn import TensorDictSequential
from torchrl.envs.utils import ExplorationType, set_exploration_type

from cppomdp_rl.envs import CPPOMDPEnv
from cppomdp_rl.training.load import load_run

OBS, ACTION, VALUE = ("sensors", "observation"), ("sensors", "action"), ("sensors", "action_value")


@torch.no_grad()
def q_gaps(run_dir: Path, num_envs: int = 256, slots: int = 200, seed: int = 11) -> dict:
    cfg, robot, sender_for = load_run(Path(run_dir))
    if cfg.env.channel != "distributed" or not cfg.strategy.learn_sensors:
        raise ValueError(f"{run_dir} is a {cfg.strategy.name!r} run: the gap needs learned buoys (djcc)")
    sender = sender_for(seed)
    qnet = getattr(sender, "sender", sender)  # CommSlotsOnly runs the buoys on the communication slots only
    env = CPPOMDPEnv(cfg.env, num_envs=num_envs, seed=seed)
    policy = TensorDictSequential(robot, sender)
    gaps, q_values, transmitted = [], [], []
    td = env.reset()
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for _ in range(slots):
            policy(td)
            rows = td["sensors", "comm_slot"][:, 0, 0] & ~td["done"][:, 0]
            if rows.any():
                q = qnet(td.select(OBS, "slot")[rows]).get(VALUE)  # [n, G, 2]: silent, transmit
                q_values.append(q)
                gaps.append(q[..., 1] - q[..., 0])
                transmitted.append(td.get(ACTION)[rows] == 1)
            _, td = env.step_and_maybe_reset(td)
    g, q, tx = torch.cat(gaps), torch.cat(q_values), torch.cat(transmitted)
    return {
        "run_dir": str(run_dir), "eta": cfg.env.eta, "decisions": g.shape[0], "buoys": g.shape[1],
        "q_silent_mean": q[..., 0].mean().item(), "q_transmit_mean": q[..., 1].mean().item(),
        "gap_mean": g.mean().item(), "gap_median": g.median().item(), "gap_p95": g.quantile(0.95).item(),
        "gap_max": g.max().item(), "transmit_preferred": (g > 0).float().mean().item(),
        "greedy_transmitted": tx.float().mean().item(), "per_buoy_gap_mean": g.mean(0).tolist(),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--envs", type=int, default=256)
    ap.add_argument("--slots", type=int, default=200)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--out", type=Path, default=None, help="also write the figures as JSON")
    a = ap.parse_args(argv)
    if a.envs < 1 or a.slots < 1:
        raise SystemExit(f"--envs={a.envs} and --slots={a.slots} must be >= 1")
    r = q_gaps(a.run_dir, a.envs, a.slots, a.seed)
    print(f"{a.run_dir} (eta {r['eta']}): {r['decisions']} communication-slot decisions x {r['buoys']} buoys")
    print(f"Q(silent) mean {r['q_silent_mean']:.3f}, Q(transmit) mean {r['q_transmit_mean']:.3f}; gap mean "
          f"{r['gap_mean']:.3f}, median {r['gap_median']:.3f}, p95 {r['gap_p95']:.3f}, max {r['gap_max']:.3f}; "
          f"transmit preferred in {r['transmit_preferred']:.2%} of decisions")
    print("per-buoy mean gap: " + " ".join(f"{x:.2f}" for x in r["per_buoy_gap_mean"]))
    if a.out:
        a.out.write_text(json.dumps(r, indent=1))


if __name__ == "__main__":
    main()
