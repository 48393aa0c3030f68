"""What a trained robot does when it fails: where it goes, what it bumps into, what it ignores.

    python experiments/robot_behaviour.py <run_dir> [--robot learned|belief|oracle] [--envs 1000] [--seed 5]

Plays one greedy episode on each of --envs fresh grids with the run's sender and its learned robot
(or a planner in its place) and counts, per episode: distinct cells visited; slots in which the
move left the robot in place (a push against the edge or an obstacle), by action and row; slots
in which its belief holds a target (a sighting it has not yet cleared by going there); and, in the
failed episodes, how many targets were left. docs/findings.md, "Why does partial-information muling fail at the laptop budget?".
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import torch
from tensordict.nn import TensorDictSequential
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

from cppomdp_rl.envs import CPPOMDPEnv
from cppomdp_rl.envs.grid import TARGET
from cppomdp_rl.training.load import load_run
from cppomdp_rl.planners import PLANNERS

ACTIONS = ("+x", "-x", "+y", "-y")


@torch.no_grad()
def behaviour(run_dir: Path, robot: str = "learned", num_envs: int = 1000, seed: int = 5) -> dict:
    cfg, learned, sender_for = load_run(run_dir)
    env = CPPOMDPEnv(cfg.env, num_envs=num_envs, seed=seed)
    actor = learned if robot == "learned" else PLANNERS[robot](env)
    policy = TensorDictSequential(actor, sender_for(seed))
    B, N = num_envs, cfg.env.N
    cells = torch.zeros(B, N * N, dtype=torch.bool)
    slots = torch.zeros(B)
    believed = torch.zeros(B)
    stuck = torch.zeros(B)
    stuck_action, stuck_row = torch.zeros(4), torch.zeros(N)
    td = env.reset()
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for _ in range(cfg.env.K):
            live = ~td["done"][:, 0]
            if not live.any():
                break
            policy(td)
            before = env.pos.clone()
            cells[live, env.grid.cell_id(before)[live]] = True
            believed += ((td["robot", "observation"][:, 0].flatten(1) == TARGET).any(-1) & live).float()
            slots += live.float()
            td = step_mdp(env.step(td))  # no reset: finished grids stay frozen
            bump = live & (env.pos == before).all(-1)
            stuck += bump.float()
            stuck_action += torch.bincount(td["robot", "action"].reshape(B)[bump], minlength=4).float()
            stuck_row += torch.bincount(env.pos[bump][:, 1], minlength=N).float()
    success = env.terminated.reshape(B)
    out = {
        "run_dir": str(run_dir), "robot": robot, "episodes": B, "success": success.float().mean().item(),
        "distinct_cells_mean": cells.sum(-1).float().mean().item(),
        "slots_in_place_mean": stuck.mean().item(),
        "slots_in_place_by_action": dict(zip(ACTIONS, (stuck_action / stuck_action.sum().clamp(min=1)).tolist())),
        "slots_in_place_top_row": (stuck_row[-1] / stuck_row.sum().clamp(min=1)).item(),
        "slots_with_a_believed_target": (believed.sum() / slots.sum()).item(),
    }
    if cfg.env.task == "muling":
        left = env.scenario.remaining()[~success]
        out["failed_with_targets_left"] = torch.bincount(left, minlength=cfg.env.n_targets + 1).tolist()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--robot", default="learned", choices=("learned", *PLANNERS))
    ap.add_argument("--envs", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--out", type=Path, default=None, help="append the result as a JSON line")
    a = ap.parse_args(argv)
    res = behaviour(a.run_dir, a.robot, a.envs, a.seed)
    print(json.dumps(res, indent=1))
    if a.out:
        with a.out.open("a") as f:
            f.write(json.dumps(res) + "\n")


if __name__ == "__main__":
    main()
