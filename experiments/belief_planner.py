"""What each channel's information is worth without any learning: the belief planner's N_step.

    python experiments/belief_planner.py [--n-test 5000] [--num-envs 1000] [--seed 7] [--out experiments/results/belief_planner]

Plays the belief planner (cppomdp_rl/planners/belief.py: plans on the robot's own observation)
and the oracle planner (true map) with every benchmark's information — OC (the whole map every
slot), CC, RC, DJCC's predetermined ALOHA buoys, no sender at all (the robot's field of view) —
and with the learned senders of the committed CJCC runs, on both tasks; muling also with a weak
target drift (`env.drift_power=32`, targets move ~1 cell per coordinate), since SPEC's drift is a
reading the paper cannot settle. Writes summary.md and results.json. docs/findings.md, "What does each channel's information buy without learning?".
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from cppomdp_rl.envs import EnvConfig
from cppomdp_rl.evaluate import EvaluateConfig, run

RUNS = Path(__file__).resolve().parent / "results" / "reproduce"  # the committed reproduction
INFORMATION = {  # label: (channel, heuristic sender)
    "OC": ("oracle", "silent"),
    "CC": ("centralized", "closest"),
    "RC": ("centralized", "random"),
    "DJCC round 1 (ALOHA)": ("distributed", "aloha"),
    "field of view only": ("distributed", "silent"),
}
PAPER = {("debris", "OC"): "< 30", ("debris", "CC"): "57", ("debris", "RC"): "100 (fails > 50%)",
         ("muling", "OC"): "22", ("muling", "CC"): "32", ("muling", "RC"): "39",
         ("debris", "CJCC"): "close to OC", ("muling", "CJCC"): "26"}


def rows(n_test: int, num_envs: int, seed: int):
    for task in ("debris", "muling"):
        for drift in ((2.0, 32.0) if task == "muling" else (2.0,)):
            for info, (channel, sender) in INFORMATION.items():
                for robot in ("oracle", "belief") if info == "OC" else ("belief",):
                    env = EnvConfig(task=task, channel=channel, drift_power=drift)
                    ec = EvaluateConfig(robot=robot, sender=sender, n_test=n_test, num_envs=num_envs, seed=seed, env=env)
                    yield dict(task=task, drift_power=drift, information=info, robot=robot), ec
            if drift == 2.0:
                for run_dir in sorted(RUNS.glob(f"cjcc_{task}_s*")):
                    ec = EvaluateConfig(run_dir=str(run_dir), robot="belief", n_test=n_test, num_envs=num_envs, seed=seed)
                    yield dict(task=task, drift_power=drift, information=f"CJCC sender ({run_dir.name})",
                               robot="belief"), ec


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n-test", type=int, default=5_000)
    ap.add_argument("--num-envs", type=int, default=1_000)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--out", type=Path, default=Path("experiments/results/belief_planner"))
    a = ap.parse_args(argv)
    results = []
    for key, ec in rows(a.n_test, a.num_envs, a.seed):
        res = run(ec)
        results.append({**key, **{k: v for k, v in res.items() if not k.startswith(("heatmap", "n_step_all"))}})
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "results.json").write_text(json.dumps({"n_test": a.n_test, "seed": a.seed, "rows": results}, indent=1))
    lines = [f"# The belief planner: N_step with each channel's information ({a.n_test} test episodes, seed {a.seed})",
             "", ("| task | drift power | information | robot | median N_step | mean | p95 | success | "
                  "tx / comm slot | collisions / comm slot | paper's learned median |"), "|" + "---|" * 11]
    for r in results:
        paper = PAPER.get((r["task"], r["information"].split(" ")[0]), "") if r["drift_power"] == 2.0 else ""
        lines.append(f"| {r['task']} | {r['drift_power']:g} | {r['information']} | {r['robot']} planner | "
                     f"{r['n_step_p50']:.0f} | {r['n_step_mean']:.1f} | {r['n_step_p95']:.0f} | "
                     f"{r['success_rate']:.1%} | {r['transmissions_per_comm_slot']:.2f} | "
                     f"{r['collisions_per_comm_slot']:.3f} | {paper} |")
    (a.out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
