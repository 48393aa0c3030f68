"""Several robots (envs/team_env.py): with one robot it is the single-robot env, slot for slot, on
both of that env's step backends; with two, the team's rules (solid robots, docking, broadcast
deliveries, shared success) on hand-made grids; and what a team config refuses."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from _pipeline import compose_cfg
from tensordict import TensorDict

from cppomdp_rl.envs import CPPOMDPEnv, EnvConfig, TeamEnv, make_env
from cppomdp_rl.envs.channels import CHANNELS
from cppomdp_rl.envs.grid import FREE, TARGET, UNKNOWN
from cppomdp_rl.envs.scenarios import SCENARIOS
from cppomdp_rl.planners import BeliefPlanner, OraclePlanner

RIGHT, LEFT, UP, DOWN = 0, 1, 2, 3
COMPARED = (("robot", "observation"), ("robot", "reward"))
SHARED = (("sensors", "observation"), ("sensors", "reward"), ("sensors", "comm_slot"), ("episode", "n_step"),
          ("episode", "success"), ("episode", "return"), ("episode", "transmissions"), ("episode", "collisions"),
          ("episode", "deliveries"), "done", "terminated", "truncated")

LINK = (("episode", "lost"), ("episode", "delayed"))


def lockstep(cfg: EnvConfig, backend: str, B: int, episodes: int, seed: int = 5) -> list[int]:
    """Plays the single-robot env (oracle planner, random sensors) and a one-robot TeamEnv on the
    same actions, asserts every output equal at every slot, and returns the finished N_steps."""
    single = CPPOMDPEnv(cfg, num_envs=B, seed=seed, backend=backend)
    team = TeamEnv(cfg, num_envs=B, seed=seed)
    planner, g = OraclePlanner(single), torch.Generator().manual_seed(seed)
    a, b = single.reset(), team.reset()
    n_steps: list[int] = []
    slot = 0
    while len(n_steps) < episodes:
        planner(a)
        a.set(("sensors", "action"), torch.randint(cfg.sensor_actions, (B, cfg.n_sensors), generator=g))
        b.set(("robot", "action"), a.get(("robot", "action"))[:, None])
        b.set(("sensors", "action"), a.get(("sensors", "action")))
        na, nb = single.step(a).get("next"), team.step(b).get("next")
        for key in COMPARED:
            assert torch.equal(na.get(key), nb.get(key)[:, 0]), (key, slot)
        for key in SHARED + LINK * (single.link is not None):
            assert torch.equal(na.get(key), nb.get(key)), (key, slot)
        done = na.get("done").squeeze(-1)
        n_steps += na.get(("episode", "n_step"))[done].flatten().tolist()
        if done.any():
            na.set("_reset", done[:, None])
            nb.set("_reset", done[:, None])
            na, nb = single.reset(na), team.reset(nb)
        a, b, slot = na.exclude("_reset"), nb.exclude("_reset"), slot + 1
    return n_steps


@pytest.mark.parametrize("task", tuple(SCENARIOS))
@pytest.mark.parametrize("channel", tuple(CHANNELS))
def test_one_robot_is_the_single_robot_env_slot_for_slot(task, channel):
    cfg = EnvConfig(task=task, channel=channel, retreat_penalty=True, targets_left_in_obs=True).validate()
    n_steps = lockstep(cfg, "torch", B=32, episodes=96)
    assert sum(n < cfg.K for n in n_steps) > len(n_steps) // 2  # the planner succeeds: docking is exercised


def test_one_robot_with_chi_on_the_executed_move_is_the_single_robot_env():
    cfg = EnvConfig(task="debris", channel="centralized", retreat_penalty=True, chi_move="executed").validate()
    lockstep(cfg, "torch", B=32, episodes=64)


@pytest.mark.parametrize("link", [{"model": "erasure", "p": 0.3},
                                  {"model": "gilbert_elliott", "p_gb": 0.2, "p_bg": 0.5, "delay": 2},
                                  {"delay": 3}], ids=("erasure", "gilbert_elliott_delayed", "delayed"))
@pytest.mark.parametrize("channel", ("centralized", "distributed"))
def test_one_robot_under_a_lossy_late_link_is_the_single_robot_env(link, channel):
    cfg = EnvConfig.from_kwargs(task="muling", channel=channel, link=link)
    lockstep(cfg, "torch", B=32, episodes=64)


@pytest.mark.slow
@pytest.mark.parametrize("backend", ("torch", "fused"))
@pytest.mark.parametrize("task", tuple(SCENARIOS))
@pytest.mark.parametrize("channel", tuple(CHANNELS))
def test_one_robot_gives_the_same_n_step_on_10000_episodes(task, channel, backend):
    cfg = EnvConfig(task=task, channel=channel).validate()
    assert len(lockstep(cfg, backend, B=1000, episodes=10_000)) >= 10_000


def team(task="muling", channel="centralized", L=2, **kw) -> tuple[TeamEnv, object]:
    env = TeamEnv(EnvConfig.from_kwargs(task=task, channel=channel, n_robots=L, **kw), num_envs=1, seed=0)
    return env, env.reset()


def place(env, robots, vessel=(6, 11), targets=None, active=None):
    env.pos = torch.tensor([robots])
    env.vessel = torch.tensor([vessel])
    if targets is not None:
        env.scenario.targets = torch.tensor([targets])
        env.scenario.active = torch.tensor([active])
    env.map = env.scenario.true_map(env.grid.cell_id(env.pos))
    return env._observe()


def step(env, td, moves, sensors=None):
    td.set(("robot", "action"), torch.tensor([moves]))
    td.set(("sensors", "action"), torch.zeros(1, env.G, dtype=torch.long) if sensors is None else sensors)
    return env.step(td).get("next")


def test_robots_start_on_distinct_cells_of_the_bottom_row():
    env = TeamEnv(EnvConfig(n_robots=3), num_envs=512, seed=1)
    env.reset()
    x = env.pos[..., 0]
    assert (env.pos[..., 1] == 0).all()
    assert ((x[:, :, None] == x[:, None, :]).sum((1, 2)) == 3).all()  # no two alike


def test_a_robot_cannot_enter_a_teammates_cell_or_one_a_teammate_also_enters():
    env, _ = team(n_targets=1)
    td = place(env, [(3, 5), (4, 5)], targets=[(0, 0)], active=[True])
    out = step(env, td, [RIGHT, DOWN])  # robot 0 into robot 1's cell, which it leaves: still refused
    assert env.pos[0].tolist() == [[3, 5], [4, 4]]
    td = place(env, [(3, 5), (5, 5)], targets=[(0, 0)], active=[True])
    step(env, td, [RIGHT, LEFT])  # both into (4, 5): neither moves
    assert env.pos[0].tolist() == [[3, 5], [5, 5]]
    td = place(env, [(5, 11), (7, 11)], vessel=(6, 11), targets=[(0, 0)], active=[False])
    out = step(env, td, [RIGHT, LEFT])  # the vessel's cell takes both: they dock there together
    assert env.pos[0].tolist() == [[6, 11], [6, 11]] and bool(out.get("terminated"))


def test_the_team_succeeds_when_the_last_robot_docks():
    env, _ = team(n_targets=1, rho=10.0, sigma=0.5)
    td = place(env, [(5, 11), (0, 2)], vessel=(6, 11), targets=[(0, 4)], active=[True])
    out = step(env, td, [RIGHT, UP])  # robot 0 reaches the vessel with a target left: it does not dock
    assert out.get(("robot", "docked"))[0, :, 0].tolist() == [False, False] and env.scenario.active.all()
    out = step(env, out, [UP, UP])  # robot 0 waits (off the map); robot 1 visits the last target
    assert not env.scenario.active.any() and not bool(out.get("done"))
    assert out.get(("robot", "docked"))[0, :, 0].tolist() == [True, False]  # the robot on the vessel docks
    out = step(env, out, [DOWN, RIGHT])  # a docked robot's move is ignored, and it earns nothing
    assert env.pos[0, 0].tolist() == [6, 11] and out.get(("robot", "reward"))[0, 0, 0] == 0
    env.pos[0, 1] = torch.tensor([7, 11])
    out = step(env, out, [DOWN, LEFT])
    assert bool(out.get("terminated")) and out.get(("episode", "n_step")).item() == 4
    assert out.get(("robot", "reward"))[0, :, 0].tolist() == [10.0, 10.0]  # ρ to every robot
    assert out.get(("sensors", "reward"))[0, 0, 0] == 20.0  # the team's reward: the robots' sum
    assert out.get(("episode", "robot_n_step"))[0].tolist() == [2, 4]
    assert out.get(("episode", "robot_docked"))[0].tolist() == [True, True]


def test_each_robot_is_credited_with_the_targets_it_visits_and_a_reset_clears_them():
    env, _ = team(n_targets=3)
    td = place(env, [(3, 5), (8, 5)], targets=[(4, 5), (9, 5), (9, 5)], active=[True, True, True])
    env.ep_targets.zero_()  # whatever the reset's own grid had visited
    out = step(env, td, [RIGHT, RIGHT])  # robot 1's cell holds two targets
    assert out.get(("episode", "robot_targets"))[0].tolist() == [1, 2] and not env.scenario.active.any()
    out.set("_reset", torch.ones(1, 1, dtype=torch.bool))
    fresh = env.reset(out).get(("episode", "robot_targets"))
    assert fresh.sum() == (~env.scenario.active).sum()  # only what was drawn on a start cell (was 3)
    # A target on the vessel's cell that two robots enter together counts once, for the first.
    td = place(env, [(5, 11), (7, 11)], vessel=(6, 11), targets=[(6, 11), (0, 0), (0, 0)], active=[True, False, False])
    env.ep_targets.zero_()
    out = step(env, td, [RIGHT, LEFT])
    assert out.get(("episode", "robot_targets"))[0].tolist() == [1, 0] and bool(out.get("terminated"))


def test_every_robot_receives_the_delivered_block_and_keeps_its_own_field_of_view():
    env, _ = team(n_targets=1)
    td = place(env, [(0, 0), (11, 0)], targets=[(5, 5)], active=[True])
    out = step(env, td, [UP, UP], sensors=torch.tensor([[4]]))  # the centre block: cells (4..7, 4..7)
    belief = out.get(("robot", "observation"))[0, :, 0]  # [L, N, N], row = y
    assert belief[0, 5, 5] == TARGET and belief[1, 5, 5] == TARGET
    assert belief[0, 1, 0] == FREE and belief[1, 1, 0] == UNKNOWN  # robot 0's view, not robot 1's
    team_view = out.get(("sensors", "observation"))[0, 0]
    assert team_view[0, 1, 0] == FREE and team_view[0, 1, 11] == FREE  # the team's freshest belief
    assert team_view[2, 1, 0] == 1 and team_view[2, 1, 11] == 2  # robot l's cell holds l + 1
    positions = out.get(("robot", "observation"))[0, :, 2]
    assert positions[0, 1, 0] == 1 and positions[0, 1, 11] == 2 and positions[1, 1, 11] == 1


def test_a_lost_message_is_lost_to_the_whole_team_and_a_late_one_reaches_every_robot():
    env, _ = team(link={"model": "erasure", "p": 1.0})
    td = place(env, [(0, 0), (11, 0)], targets=[(5, 5)], active=[True])
    out = step(env, td, [UP, UP], sensors=torch.tensor([[4]]))  # the centre block, lost
    assert (out.get(("robot", "observation"))[0, :, 0, 5, 5] == UNKNOWN).all()
    assert out.get(("episode", "lost")).item() == 1
    env, _ = team(link={"delay": 2})
    td = place(env, [(0, 0), (11, 0)], targets=[(5, 5)], active=[True])
    out = step(env, td, [UP, UP], sensors=torch.tensor([[4]]))  # sent at slot 0 (the map of slot 1)
    for _ in range(2):  # d = 2 slots later: slot 3
        assert (out.get(("robot", "observation"))[0, :, 0, 5, 5] == UNKNOWN).all()
        out = step(env, out, [UP, UP])
    obs = out.get(("robot", "observation"))[0]
    assert (obs[:, 0, 5, 5] == TARGET).all() and (obs[:, 1, 5, 5] == 2).all()  # AoI d on arrival, both robots
    assert out.get(("episode", "delayed")).item() == 1


def test_a_scheduled_block_reaches_only_the_robot_nearest_it():
    env, _ = team(delivery="scheduled", link={"delay": 1})
    td = place(env, [(0, 0), (9, 3)], targets=[(5, 5)], active=[True])
    env.belief[:] = UNKNOWN  # forget the random starts' views
    out = step(env, td, [UP, UP], sensors=torch.tensor([[4]]))  # the centre block (4..7, 4..7), late by a slot
    out = step(env, out, [UP, UP], sensors=torch.tensor([[0]]))
    belief = out.get(("robot", "observation"))[0, :, 0]
    assert belief[1, 5, 5] == TARGET and belief[0, 5, 5] == UNKNOWN  # robot 1, at (9, 5), is the nearer
    env.pos[0, 1] = torch.tensor([11, 11])
    for _ in range(3):  # on to the next communication slot (K_p = 5), robot 0 near the bottom-left block
        out = step(env, out, [RIGHT, DOWN])
    out = step(env, out, [RIGHT, DOWN], sensors=torch.tensor([[0]]))  # block 0: (0..3, 0..3), arrives at slot 6
    out = step(env, out, [RIGHT, DOWN])
    belief = out.get(("robot", "observation"))[0, :, 0]
    assert belief[0, 0, 3] == FREE and belief[1, 0, 3] == UNKNOWN  # (3, 0): in no robot's view so far


@pytest.mark.parametrize("task,n_targets", (("muling", 4), ("debris", 2)))
def test_the_oracle_planner_brings_a_team_home(task, n_targets):
    env = TeamEnv(EnvConfig(task=task, channel="oracle", n_robots=2, n_targets=n_targets), num_envs=64, seed=3)
    planner, td = OraclePlanner(env), env.reset()
    for _ in range(env.cfg.K):
        planner(td)
        td.set(("sensors", "action"), torch.zeros(64, 1, dtype=torch.long))
        td = env.step(td).get("next")
    assert env.terminated.float().mean() > 0.9


def test_make_env_picks_the_env_of_the_config():
    assert type(make_env(EnvConfig())) is CPPOMDPEnv
    assert type(make_env(EnvConfig(n_robots=2))) is TeamEnv
    with pytest.raises(ValueError, match="env.n_robots=2: CPPOMDPEnv has one robot"):
        CPPOMDPEnv(EnvConfig(n_robots=2))


@pytest.mark.parametrize("kwargs,key", [
    ({"n_robots": 13}, "env.n_robots=13"),
    ({"n_robots": 0}, "env.n_robots=0"),
    ({"n_targets": 9}, "env.n_targets=9"),
    ({"delivery": "scheduled"}, "env.delivery='scheduled'.*one robot"),
    ({"delivery": "scheduled", "n_robots": 2, "channel": "oracle"}, "env.delivery='scheduled'.*oracle"),
    ({"delivery": "scheduled", "n_robots": 2, "channel": "distributed", "robots_send": "aloha"},
     "env.delivery='scheduled'.*robots that send"),
    ({"delivery": "multicast", "n_robots": 2}, "env.delivery='multicast'"),
])
def test_a_team_the_model_cannot_hold_is_refused_naming_the_key(kwargs, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.").replace(r"\.*", ".*")):
        EnvConfig.from_kwargs(**kwargs)


@pytest.mark.parametrize("override,key", [
    ("env_backend=fused", "env_backend='fused'"),
    ("robot.prioritized=true", "robot.prioritized=True"),
    ("robot.n_steps=3", "robot.n_steps=3"),
    ("learner@robot=pqn", "learner@robot='pqn'"),
])
def test_a_team_run_refuses_what_it_does_not_cover_before_any_work(override, key):
    with pytest.raises(ValueError, match=key):
        compose_cfg("+experiment=cc_muling_2robots", "budget=smoke", override)


def test_the_fused_step_refuses_a_team():
    with pytest.raises(ValueError, match="backend='fused'"):
        TeamEnv(EnvConfig(n_robots=2), backend="fused")


@pytest.mark.parametrize("task", ["muling", "debris"])
def test_each_robot_of_a_team_plans_alone_on_its_own_belief(task):
    """The belief planner on a team's [B, L, ...] observation moves robot l as it would move a lone
    robot with robot l's belief, AoI and cell (its teammates' marks, 2, are not its own)."""
    env = TeamEnv(EnvConfig(task=task, n_robots=3, n_targets=4 if task == "muling" else 2,
                            targets_left_in_obs=True), num_envs=16, seed=2)
    td, planner, g = env.reset(), BeliefPlanner(env), torch.Generator().manual_seed(0)
    for _ in range(12):  # a few slots in, so that beliefs and AoIs differ between robots
        td.set(("robot", "action"), torch.randint(4, (16, 3), generator=g))
        td.set(("sensors", "action"), torch.zeros(16, env.cfg.n_sensors, dtype=torch.long))
        td = env.step(td).get("next")
    team_moves = planner(td.clone()).get(("robot", "action"))
    assert team_moves.shape == (16, 3)
    for robot in range(3):
        alone = td.get(("robot", "observation"))[:, robot].clone()
        alone[:, 2][alone[:, 2] == 2] = 0  # only itself on the position channel
        lone = TensorDict({"robot": TensorDict({"observation": alone}, batch_size=[16])}, batch_size=[16])
        moves = planner(lone).get(("robot", "action"))
        assert torch.equal(moves, team_moves[:, robot]), robot


def test_a_team_is_evaluated_with_the_belief_planner():
    from cppomdp_rl.senders import make_sender
    from cppomdp_rl.training.evaluation import evaluate

    cfg = EnvConfig(task="muling", n_robots=2, n_targets=4).validate()
    res = evaluate(cfg, "belief", make_sender("closest", cfg), 24, 8, seed=1, backend="torch")
    assert res["episodes"] == 24 and len(res["robot_n_step_p50"]) == 2
    assert res["success_rate"] > 0  # two planners on CC's blocks finish some of 24 missions
    # Every target is visited once, by one robot: all four on a success, some on a failure.
    visits = sum(res["robot_targets_mean"])
    assert 4 * res["success_rate"] <= visits <= 4 and 0.5 <= res["target_lead_share"] <= 1


def test_the_evaluate_command_prints_a_teams_per_robot_figures(capsys):
    from cppomdp_rl.cli.evaluate import EvaluateConfig, run

    env = EnvConfig(task="muling", n_robots=2, n_targets=4)
    res = run(EvaluateConfig(robot="oracle", n_test=16, num_envs=8, env=env))
    line = capsys.readouterr().out.splitlines()[-1]
    assert line.startswith("per robot: docked median") and f"lead robot's share {res['target_lead_share']:.0%}" in line


def test_the_target_split_reads_each_episodes_visits_per_robot():
    from cppomdp_rl.training.evaluation import target_split

    split = target_split(np.array([[2, 2], [4, 0], [0, 0], [3, 1]]))
    assert split["robot_targets_mean"] == [2.25, 0.75]
    assert split["target_lead_share"] == pytest.approx((0.5 + 1 + 0.75) / 3)  # the episode without visits is left out
    assert split["targets_every_robot_rate"] == 0.5
    assert target_split(np.zeros((3, 2)))["target_lead_share"] is None


def test_a_team_experiment_is_named_for_its_team():
    cfg = compose_cfg("+experiment=djcc_muling_2robots", "budget=smoke")
    assert cfg.experiment == "djcc_muling_2robots" and (cfg.env.n_robots, cfg.env.n_targets) == (2, 4)
    cfg = compose_cfg("+experiment=cc_debris", "env.n_robots=3", "budget=smoke")
    assert cfg.experiment == "cc_debris_3robots"
    assert compose_cfg("+experiment=cc_muling_2robots_scheduled", "budget=smoke").experiment == "cc_muling_2robots_scheduled"


@pytest.mark.slow
def test_a_team_trains_and_evaluates_with_per_robot_figures(tmp_path):
    from cppomdp_rl.training.run import run_experiment

    cfg = compose_cfg("+experiment=cjcc_muling_2robots", "budget=smoke", "progress=false", "figures=false")
    result = run_experiment(cfg, tmp_path / "run")
    ev = result["evaluation"]
    assert len(ev["robot_n_step_p50"]) == 2 and len(ev["robot_docked_rate"]) == 2
    assert result["oracle_planner"]["success_rate"] > 0.5  # the planner drives the same team


@pytest.mark.parametrize("mixer", ("vdn", "qmix"))
def test_a_team_of_robots_mixes_its_values_on_the_summed_reward(mixer):
    from tensordict.nn import TensorDictSequential
    from torchrl.collectors import Collector

    from cppomdp_rl.learners import make_learner
    from cppomdp_rl.learners.dqn import DQNConfig
    from cppomdp_rl.senders import make_sender

    env_cfg = EnvConfig(n_robots=2, n_targets=4).validate()
    learner = make_learner("robot", DQNConfig(network="mlp", learner=mixer, batch_size=16, warmup=16), env_cfg)
    env = TeamEnv(env_cfg, num_envs=4, seed=0)
    policy = TensorDictSequential(learner.explore, make_sender("closest", env_cfg))
    batch = next(iter(Collector(env, policy, frames_per_batch=32, total_frames=32)))
    out = learner.transitions(batch)
    robots = batch.get(("next", "robot", "reward")).sum(-2).reshape(-1, 1)
    assert torch.equal(out.get(("next", "team", "reward")), robots)  # the team's reward: the robots' sum
    learner.add(batch)
    before = [p.clone() for p in learner._value_params()]
    assert learner.update() is not None
    assert any(not torch.equal(a, b) for a, b in zip(before, learner._value_params()))  # networks and mixer move
    td = learner.loss.mixer_network(out[:3].select(("robot", "observation")).set(
        ("robot", "chosen_action_value"), torch.tensor([[[1.0], [2.0]], [[0.0], [-1.0]], [[3.0], [3.0]]])))
    if mixer == "vdn":
        assert torch.equal(td.get(("team", "chosen_action_value")), torch.tensor([[3.0], [-1.0], [6.0]]))
    with pytest.raises(ValueError, match="robot.learner='vdn'"):
        compose_cfg("+experiment=cc_muling", "budget=smoke", "robot.learner=vdn")


@pytest.mark.parametrize("network", ("tiled", "mlp"))
def test_a_team_network_is_shared_shared_with_an_id_or_one_per_robot(network):
    from cppomdp_rl.learners import greedy_policy
    from cppomdp_rl.learners.dqn import DQNConfig

    env_cfg = EnvConfig(n_robots=2, n_targets=4).validate()
    obs = TeamEnv(env_cfg, num_envs=3, seed=0).reset().get(("robot", "observation"))
    same = obs[:, :1].expand(-1, 2, -1, -1, -1).contiguous()  # both robots see robot 0's observation
    q = {}
    for kind in ("shared", "shared_id", "independent"):
        torch.manual_seed(0)
        net = greedy_policy("robot", DQNConfig(network=network, width=8, team_network=kind), env_cfg)[0].module
        q[kind] = net(same)
        assert q[kind].shape == (3, 2, 4)
        n = sum(p.numel() for p in net.parameters())
        q[kind + "_params"] = n
    assert torch.equal(q["shared"][:, 0], q["shared"][:, 1])  # one network: the same view, the same values
    assert not torch.allclose(q["shared_id"][:, 0], q["shared_id"][:, 1])  # the id tells them apart
    assert not torch.allclose(q["independent"][:, 0], q["independent"][:, 1])  # two networks
    assert q["independent_params"] > 1.9 * q["shared_params"]
    with pytest.raises(ValueError, match="robot.team_network='independent'"):
        compose_cfg("+experiment=cc_muling", "budget=smoke", "robot.team_network=independent")
