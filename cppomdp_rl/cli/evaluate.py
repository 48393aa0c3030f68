"""Evaluate a robot policy with a sender over N episodes; print N_step statistics.

    python -m cppomdp_rl.cli.evaluate robot=oracle sender=closest env.task=debris n_test=1000
    python -m cppomdp_rl.cli.evaluate robot=random env.channel=distributed sender=aloha
    python -m cppomdp_rl.cli.evaluate robot=belief sender=closest env.task=muling n_test=10000
    python -m cppomdp_rl.cli.evaluate run_dir=outputs/cjcc_muling/<time> n_test=10000 seed=7

With run_dir, the run's saved policies (checkpoints/policy.pt) act greedily with the sender of
its last phase, on the run's own env config (`robot=belief` swaps the learned robot for the belief
planner, to see what the learned sender's deliveries are worth to it); `out=<file.json>` also
writes the figures as JSON.

    python -m cppomdp_rl.cli.evaluate run_dir=experiments/results/reproduce/cc_muling_s0 robot=sb3_dqn train_seed=0

`robot=sb3_dqn|sb3_qrdqn` with a benchmark run first trains Stable-Baselines3's DQN (sb3-contrib's
QR-DQN) in the run's world for the run's episodes (cppomdp_rl/interop/sb3_reference.py; needs
`pip install -e .[interop]`), then evaluates it as the run's robot would be.
`run_test_grids=true` plays the run's own test grids (its evaluation seed) instead of `seed`'s.

    python -m cppomdp_rl.cli.evaluate -m +study=belief_planner

runs an evaluation study (cppomdp_rl/studies/evaluation_study.py): one row per job, then its table and page.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import hydra
from hydra.core.config_store import ConfigStore

from ..config import CONF_DIR, MAX_SEED
from ..envs import EnvConfig
from ..machine import keep_freed_memory
from ..planners import ROBOTS, RandomRobot
from ..studies.evaluation_study import EvaluationStudyConfig, done, row_path, write_row
from ..training.evaluation import evaluate, evaluation_seed
from ..interop import SB3_ROBOTS  # the names only: SB3 itself is imported when one is asked for
from .common import PlayConfig, check_output, check_play, players, run_cli


@dataclass
class EvaluateConfig(PlayConfig):
    train_seed: int = 0  # robot=sb3_*: the seed SB3 trains with (its grids and its networks)
    run_test_grids: bool = False  # with run_dir: the run's own test grids (its evaluation seed), not seed's
    n_test: int = 1000
    num_envs: int = 500
    threads: int = 0  # torch intra-op threads, as in training; 0 keeps torch's default
    out: Optional[str] = None  # a new .json file outside any run folder (cli/common.py: check_output)
    study: EvaluationStudyConfig = field(default_factory=EvaluationStudyConfig)


ConfigStore.instance().store(name="evaluate_schema", node=EvaluateConfig)


def run(ec: EvaluateConfig) -> dict:
    for key in ("n_test", "num_envs"):
        if getattr(ec, key) < 1:
            raise ValueError(f"{key}={getattr(ec, key)!r} is invalid: must be >= 1")
    if ec.out:
        check_output("out", [Path(ec.out)], ec.overwrite)
    check_play(ec, ROBOTS + SB3_ROBOTS)
    if ec.threads < 0:
        raise ValueError(f"threads={ec.threads!r} is invalid: must be >= 0 (0 keeps torch's default)")
    if ec.threads:
        import torch

        torch.set_num_threads(ec.threads)
    keep_freed_memory()  # the same numbers, fewer page faults (machine.py)
    if (ec.robot in SB3_ROBOTS or ec.run_test_grids) and not ec.run_dir:
        key = "run_test_grids=True" if ec.run_test_grids else f"robot={ec.robot!r}"
        raise ValueError(f"{key} needs run_dir= (a finished run whose world and episodes it takes)")
    if not 0 <= ec.train_seed <= MAX_SEED:
        raise ValueError(f"train_seed={ec.train_seed!r} is invalid: must be an integer in [0, 2**63-1]")
    seed_of = lambda cfg, seed: evaluation_seed(cfg.seed) if ec.run_test_grids else seed  # noqa: E731
    env_cfg, sender, learned, name, seed, loaded = players(ec, seed_of)
    if loaded:
        experiment = loaded[0].experiment
        label = f"{experiment} (learned)" if name == "learned" else f"{experiment}: {name} robot, the run's sender"
    else:
        label = f"{name} robot, {ec.sender} sender, {env_cfg.task}/{env_cfg.channel}"
    row = study_row(ec, env_cfg, name)
    if row and row[1] is not None:
        print(f"{row[0]}: already done (N_step median {row[1]['n_step_p50']:.0f}); nothing evaluated")
        return row[1]
    if name == "learned":
        robot = learned
    elif name == "random":
        robot = RandomRobot(seed=ec.seed)
    elif name in SB3_ROBOTS:
        from ..interop.sb3_reference import SB3Robot, train_reference

        _, model, episodes = train_reference(ec.run_dir, name, ec.train_seed, ec.device, loaded=loaded)
        robot = SB3Robot(model)
        label = f"{loaded[0].experiment}: {name} trained {episodes} episodes in the run's world (train_seed={ec.train_seed})"
    else:
        robot = name  # a planner: evaluate() builds it on the env it plans in
    res = evaluate(env_cfg, robot, sender, ec.n_test, ec.num_envs, seed, ec.device, ec.env_backend)
    if row:
        labels = dict(task=env_cfg.task, drift_power=env_cfg.drift_power, information=ec.study.information,
                      robot=name, variant=ec.study.variant)
        write_row(row[0], ec, labels, res)
    print(f"{label}: {res['episodes']} episodes")
    print("N_step mean {n_step_mean:.2f}  p5 {n_step_p5:.0f}  p25 {n_step_p25:.0f}  median {n_step_p50:.0f}  "
          "p75 {n_step_p75:.0f}  p95 {n_step_p95:.0f}  success {success_rate:.1%}  "
          "tx/slot {transmissions_per_comm_slot:.2f}  collisions/slot {collisions_per_comm_slot:.3f}".format(**res))
    if "robot_n_step_p50" in res:  # a team
        print(team_line(res))
    if ec.out:
        Path(ec.out).write_text(json.dumps({k: v for k, v in res.items() if k != "n_step_all"}, indent=1))
    return res


def team_line(res: dict) -> str:
    """A team's per-robot figures: docking, and on muling the targets each robot visited."""
    join = lambda values, fmt: " / ".join(format(v, fmt) for v in values)  # noqa: E731
    line = (f"per robot: docked median {join(res['robot_n_step_p50'], '.0f')}, "
            f"docked {join(res['robot_docked_rate'], '.1%')}")
    if res.get("target_lead_share") is not None:
        line += (f", targets {join(res['robot_targets_mean'], '.2f')} (the lead robot's share "
                 f"{res['target_lead_share']:.0%}, every robot visits one in {res['targets_every_robot_rate']:.0%})")
    return line


def study_row(ec: EvaluateConfig, env_cfg: EnvConfig, robot: str):
    """(row path, its recorded figures or None) of an evaluation study's job; None outside a study.
    A study's label keys are checked here, before the (long) evaluation starts."""
    if ec.study.name is None:
        return None
    if ec.study.kind != "evaluation":
        raise ValueError(f"study.kind={ec.study.kind!r} is invalid: `python -m cppomdp_rl.cli.evaluate` runs "
                         "evaluation studies ('evaluation'); training studies run with `python -m cppomdp_rl`")
    if not ec.study.information:
        raise ValueError("study.information='' is invalid: an evaluation study's variant labels its row")
    path = row_path(ec.study, env_cfg.task, env_cfg.drift_power)
    return path, done(path, ec)


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="evaluate")
def main(cfg) -> None:
    run_cli(run, cfg, "evaluation stopped by a signal; nothing written")  # out= is written last


if __name__ == "__main__":
    from .common import hydra_entry

    hydra_entry(main)
