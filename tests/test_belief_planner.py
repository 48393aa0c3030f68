"""The belief planner: plans on the robot's own observation, never on the true map."""

from __future__ import annotations

import pytest
import torch
from torchrl.envs.utils import step_mdp

from _helpers import TASKS, make_env
from cppomdp_rl import EnvConfig
from cppomdp_rl.cli.evaluate import EvaluateConfig, run
from cppomdp_rl.planners import BeliefPlanner
from cppomdp_rl.senders import make_sender
from cppomdp_rl.training.evaluation import evaluate

N = 12


def played(task, channel, sender, B=16, slots=12, seed=4):
    env = make_env(task, channel, B=B, seed=seed)
    robot, send = BeliefPlanner(env), make_sender(sender, env.cfg)
    td = env.reset()
    for _ in range(slots):
        td = step_mdp(env.step(send(robot(td))))
    return env, robot, td


def test_actions_ignore_the_true_target_positions():
    """Moving the true targets (not the belief) changes nothing: the planner reads no privileged map."""
    env, robot, td = played("muling", "centralized", "closest")
    before = robot(td.clone())["robot", "action"]
    env.scenario.targets = torch.randint(0, N, env.scenario.targets.shape)
    after = robot(td.clone())["robot", "action"]
    assert torch.equal(before, after)
    env.scenario.active = ~env.scenario.active  # but the count of targets left is read
    assert not torch.equal(before, robot(td.clone())["robot", "action"])


def test_goes_to_a_believed_target_then_home():
    env, robot, td = played("muling", "centralized", "closest", B=2, slots=0)
    obs = torch.zeros(2, 4, N, N, dtype=torch.uint8)
    obs[:, 0], obs[:, 1] = 1, 0  # everything known free, just seen
    obs[:, 2, 5, 5] = 1  # robot at (x=5, y=5)
    obs[:, 3, N - 1, 2] = 1  # vessel at (x=2, y=N-1)
    obs[0, 0, 5, 9] = 3  # grid 0 believes a target at (x=9, y=5): move +x (action 0)
    td.set(("robot", "observation"), obs)
    env.scenario.active = torch.tensor([[True, False], [False, False]])  # grid 1: none left, go home
    act = robot(td)["robot", "action"].tolist()
    assert act[0] == 0
    assert act[1] in (1, 2)  # -x or +y both shorten the way to the vessel


@pytest.mark.parametrize("task", TASKS)
def test_matches_the_oracle_planner_when_the_map_is_delivered_every_slot(task):
    cfg = EnvConfig(task=task, channel="oracle").validate()
    sender = make_sender("silent", cfg)
    belief = evaluate(cfg, "belief", sender, 400, 200, seed=3)
    oracle = evaluate(cfg, "oracle", sender, 400, 200, seed=3)
    assert belief["success_rate"] == 1.0
    assert belief["n_step_p50"] <= oracle["n_step_p50"] + 2


@pytest.mark.parametrize("task", TASKS)
def test_partial_information_costs_steps_but_it_still_finishes(task):
    cfg = EnvConfig(task=task, channel="centralized").validate()
    cc = evaluate(cfg, "belief", make_sender("closest", cfg), 400, 200, seed=3)
    full = evaluate(EnvConfig(task=task, channel="oracle").validate(), "belief",
                    make_sender("silent", EnvConfig(channel="oracle")), 400, 200, seed=3)
    assert cc["success_rate"] > 0.75
    assert full["n_step_p50"] + 10 < cc["n_step_p50"] < 80


def test_bad_arguments_are_named():
    env = make_env("muling", "centralized", B=2, seed=0)
    with pytest.raises(ValueError, match="staleness=-1"):
        BeliefPlanner(env, staleness=-1)
    with pytest.raises(ValueError, match="robot='planner'"):
        evaluate(env.cfg, "planner", make_sender("closest", env.cfg), 4, 2, seed=0)


@pytest.mark.e2e
def test_evaluate_puts_the_planner_beside_a_runs_learned_sender(smoke_run):
    run_dir, _ = smoke_run("cjcc_muling")
    learned = run(EvaluateConfig(run_dir=str(run_dir), n_test=40, num_envs=40, seed=2))
    planner = run(EvaluateConfig(run_dir=str(run_dir), robot="belief", n_test=40, num_envs=40, seed=2))
    assert planner["transmissions_per_comm_slot"] == learned["transmissions_per_comm_slot"] == 1.0
    assert planner["success_rate"] > learned["success_rate"] + 0.3  # a smoke-trained robot barely moves
    with pytest.raises(ValueError, match="robot='nope'"):
        run(EvaluateConfig(run_dir=str(run_dir), robot="nope", n_test=4, num_envs=4))
