"""Evaluate a robot policy with a sender over N episodes; print N_step statistics.

    python -m cppomdp_rl.evaluate robot=oracle sender=closest env.task=debris n_test=1000
    python -m cppomdp_rl.evaluate robot=random env.channel=distributed sender=aloha
    python -m cppomdp_rl.evaluate robot=belief sender=closest env.task=muling n_test=10000
    python -m cppomdp_rl.evaluate run_dir=outputs/cjcc_muling/<time> n_test=10000 seed=7

With run_dir, the run's saved policies (checkpoints/policy.pt) act greedily with the sender of
its last phase, on the run's own env config (`robot=belief` swaps the learned robot for the belief
planner, to see what the learned sender's deliveries are worth to it); `out=<file.json>` also
writes the figures as JSON.

    python -m cppomdp_rl.evaluate -m +study=belief_planner

runs an evaluation study (cppomdp_rl/evaluation_study.py): one row per job, then its table and page.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import hydra
from hydra.core.config_store import ConfigStore

from .cli import run_cli

from .envs import EnvConfig
from .evaluation_study import EvaluationStudyConfig, done, row_path, write_row
from .planners import PLANNERS, RandomRobot

ROBOTS = ("random", *PLANNERS)


@dataclass
class EvaluateConfig:
    run_dir: Optional[str] = None
    # "random", "oracle" (plans on the true map) or "belief" (plans on the robot's own view); omitted:
    # the run's learned robot with run_dir, the oracle planner without. With run_dir, a named robot
    # plays with the run's (learned) sender.
    robot: Optional[str] = None
    sender: str = "closest"  # without run_dir: a heuristic sender name
    n_test: int = 1000
    num_envs: int = 500
    seed: int = 12345
    device: str = "cpu"
    env_backend: str = "auto"  # the simulator's step (see TrainConfig.env_backend)
    threads: int = 0  # torch intra-op threads, as in training; 0 keeps torch's default
    out: Optional[str] = None  # a new .json file outside any run folder (cli.check_output)
    overwrite: bool = False  # out= may replace an existing file
    env: EnvConfig = field(default_factory=EnvConfig)
    study: EvaluationStudyConfig = field(default_factory=EvaluationStudyConfig)


ConfigStore.instance().store(name="evaluate_schema", node=EvaluateConfig)


def load_run(run_dir: Path, device: str = "cpu"):
    """(TrainConfig, robot greedy policy, sender factory) of a finished run: its greedy networks
    and saved weights only, without a Trainer (no optimizer, replay buffer or global seeding)."""
    from .learners.dqn import greedy_policy
    from .strategies import strategy_of
    from .training import checkpoint
    from .training.rounds import schedule
    from .training.run import load_run_config

    cfg = load_run_config(run_dir, key="run_dir")
    cfg.device = device
    policy = Path(run_dir) / "checkpoints" / "policy.pt"
    if not policy.is_file() and (Path(run_dir) / "results.json").is_file():
        raise checkpoint.CheckpointError(
            f"{run_dir} holds a finished run's results but not its policies ({policy}): a run kept without "
            "weights; its training folder (<study.runs_dir>/<study>/<run>) has them, or train it again "
            "(docs/results_policy.md)")
    state = checkpoint.load(policy, allow_unchecked=True)  # committed runs predate checksums
    groups = ("robot", "sensors") if cfg.strategy.learn_sensors else ("robot",)
    import torch

    with torch.random.fork_rng(devices=[]):  # initialising the networks leaves the caller's generator as it was
        policies = {g: greedy_policy(g, getattr(cfg, g), cfg.env, device, cfg.precision) for g in groups}
    for g, policy in policies.items():
        policy.load_state_dict(state[g])
    b = cfg.budget
    last = schedule(cfg.strategy.learn_sensors, b.n_rounds, b.robot_episodes, b.sensor_episodes)[-1]
    strategy = strategy_of(cfg)
    return cfg, policies["robot"], lambda seed: strategy.sender_for(last, policies, cfg, seed)


def run(ec: EvaluateConfig) -> dict:
    from .senders import make_sender
    from .training.evaluation import evaluate

    from .config import MAX_SEED, check_device

    from .cli import check_output

    for key in ("n_test", "num_envs"):
        if getattr(ec, key) < 1:
            raise ValueError(f"{key}={getattr(ec, key)!r} is invalid: must be >= 1")
    if ec.out:
        check_output("out", [Path(ec.out)], ec.overwrite)
    if not 0 <= ec.seed <= MAX_SEED:
        raise ValueError(f"seed={ec.seed!r} is invalid: must be an integer in [0, 2**63-1]")
    check_device(ec.device)
    if ec.threads < 0:
        raise ValueError(f"threads={ec.threads!r} is invalid: must be >= 0 (0 keeps torch's default)")
    if ec.threads:
        import torch

        torch.set_num_threads(ec.threads)
    if ec.robot is not None and ec.robot not in ROBOTS:
        raise ValueError(f"robot={ec.robot!r} is invalid: must be one of {ROBOTS} (or omitted with run_dir)")
    if ec.run_dir:
        cfg, learned, sender_for = load_run(Path(ec.run_dir), ec.device)
        env_cfg, sender = cfg.env, sender_for(ec.seed)
        name = ec.robot or "learned"
        label = f"{cfg.experiment} (learned)" if name == "learned" else f"{cfg.experiment}: {name} robot, the run's sender"
    else:
        env_cfg, name = ec.env.validate(), ec.robot or "oracle"
        sender = make_sender(ec.sender, env_cfg, seed=ec.seed)
        label = f"{name} robot, {ec.sender} sender, {env_cfg.task}/{env_cfg.channel}"
    if name == "learned":
        robot = learned
    elif name == "random":
        robot = RandomRobot(seed=ec.seed)
    else:
        robot = name  # a planner: evaluate() builds it on the env it plans in
    row = study_row(ec, env_cfg, name)
    if row and row[1] is not None:
        print(f"{row[0]}: already done (N_step median {row[1]['n_step_p50']:.0f}); nothing evaluated")
        return row[1]
    res = evaluate(env_cfg, robot, sender, ec.n_test, ec.num_envs, ec.seed, ec.device, ec.env_backend)
    if row:
        labels = dict(task=env_cfg.task, drift_power=env_cfg.drift_power, information=ec.study.information,
                      robot=name, variant=ec.study.variant)
        write_row(row[0], ec, labels, res)
    print(f"{label}: {res['episodes']} episodes")
    print("N_step mean {n_step_mean:.2f}  p5 {n_step_p5:.0f}  p25 {n_step_p25:.0f}  median {n_step_p50:.0f}  "
          "p75 {n_step_p75:.0f}  p95 {n_step_p95:.0f}  success {success_rate:.1%}  "
          "tx/slot {transmissions_per_comm_slot:.2f}  collisions/slot {collisions_per_comm_slot:.3f}".format(**res))
    if ec.out:
        Path(ec.out).write_text(json.dumps({k: v for k, v in res.items() if k != "n_step_all"}, indent=1))
    return res


def study_row(ec: EvaluateConfig, env_cfg: EnvConfig, robot: str):
    """(row path, its recorded figures or None) of an evaluation study's job; None outside a study.
    A study's label keys are checked here, before the (long) evaluation starts."""
    if ec.study.name is None:
        return None
    if ec.study.kind != "evaluation":
        raise ValueError(f"study.kind={ec.study.kind!r} is invalid: `python -m cppomdp_rl.evaluate` runs "
                         "evaluation studies ('evaluation'); training studies run with `python -m cppomdp_rl`")
    if not ec.study.information:
        raise ValueError("study.information='' is invalid: an evaluation study's variant labels its row")
    path = row_path(ec.study, env_cfg.task, env_cfg.drift_power)
    return path, done(path, ec)


@hydra.main(version_base="1.3", config_path="../conf", config_name="evaluate")
def main(cfg) -> None:
    run_cli(run, cfg, "evaluation stopped by a signal; nothing written")  # out= is written last


if __name__ == "__main__":
    from .cli import hydra_entry

    hydra_entry(main)
