"""Does a trained run's sender follow the robot? Its own test episodes replayed, deliveries by the
block the robot was in when each block was sent (Figs. 7-8 read jointly).

    python experiments/delivered_blocks.py experiments/results/paper_budget/djcc_debris_s0 [--out <run>/delivered_blocks.json]

Replays the run's greedy robot and sender on its own test grids (the seed, count and batch of the
run's evaluation), checks that every test episode's N_step equals the committed n_step_test.npy,
and reads `robot_block_share`, the share of the deliveries that were the robot's own block (CC: 1,
a sender that ignores the robot: about 1/9), `robot_block_information`, I(robot's block; delivered
block) / H(robot's block) (CC: 1, one fixed buoy or a random block: 0), and the 9 x 9 matrix behind
them (rows: the robot's block, columns: the delivered block). Runs trained since the evaluation
records them have them in results.json already; this reads them for the runs committed before.
docs/findings.md, "Do centralised training or counterfactual credit make the buoys coordinate?".
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from cppomdp_rl.training.load import load_run
from cppomdp_rl.training.evaluation import evaluate
from cppomdp_rl.training.run import evaluation_seed


def delivered_blocks(run_dir: Path) -> dict:
    cfg, robot, sender_for = load_run(Path(run_dir))
    if cfg.env.channel == "oracle":
        raise ValueError(f"{run_dir} is an {cfg.strategy.name!r} run: the oracle channel sends no blocks")
    seed, b = evaluation_seed(cfg.seed), cfg.budget
    res = evaluate(cfg.env, robot, sender_for(seed), b.n_test, b.eval_envs, seed, "cpu", cfg.env_backend)
    committed = np.load(Path(run_dir) / "n_step_test.npy")
    replayed = np.asarray(res["n_step_all"], dtype=committed.dtype)
    if not np.array_equal(replayed, committed):
        differ = int((replayed != committed).sum()) if replayed.shape == committed.shape else "all"
        raise SystemExit(f"{run_dir}: the replay is not the run's evaluation ({differ} of {committed.size} "
                         "test episodes' N_step differ from n_step_test.npy); nothing written")
    return {"run_dir": str(run_dir), "episodes": res["episodes"], "n_step_identical": True,
            "robot_block_share": res["robot_block_share"], "robot_block_information": res["robot_block_information"],
            "heatmap_blocks_by_robot_block": res["heatmap_blocks_by_robot_block"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--out", type=Path, default=None, help="also write the figures as JSON")
    a = ap.parse_args(argv)
    r = delivered_blocks(a.run_dir)
    m = np.asarray(r["heatmap_blocks_by_robot_block"])
    share, info = r["robot_block_share"], r["robot_block_information"]
    print(f"{a.run_dir}: {r['episodes']} test episodes replayed, N_step identical; deliveries of the robot's own "
          f"block: {'none delivered' if share is None else f'{share:.1%}'}; information on the robot's block: "
          f"{'—' if info is None else f'{info:.2f}'}")
    print("by the robot's block (row), % of deliveries that were its own / most-sent block:")
    for i, row in enumerate(m):
        if row.sum() > 0:
            print(f"  robot in {i}: {row.sum():.1%} of deliveries, own {row[i] / row.sum():.0%}, "
                  f"most sent {int(row.argmax())} ({row.max() / row.sum():.0%})")
    if a.out:
        a.out.write_text(json.dumps(r, indent=1))


if __name__ == "__main__":
    main()
