"""Robots that send (env.robots_send, envs/channels/robot_senders.py): a robot's view on the buoys'
collision channel reaches its teammates when it is the slot's only transmission; robots that never
send leave the team env as it was; and what such a config refuses."""

from __future__ import annotations

import pytest
import torch
from _pipeline import compose_cfg

from cppomdp_rl.envs import EnvConfig, TeamEnv
from cppomdp_rl.envs.grid import FREE, TARGET, UNKNOWN
from cppomdp_rl.planners import OraclePlanner

RIGHT, LEFT, UP, DOWN = 0, 1, 2, 3
SEND = 4  # a learned sender's action: move + 4·send
OUTPUTS = (("robot", "observation"), ("robot", "reward"), ("sensors", "observation"), ("sensors", "reward"),
           ("episode", "n_step"), ("episode", "collisions"), ("episode", "deliveries"), "done")


def play_pair(a_cfg: EnvConfig, b_cfg: EnvConfig, slots: int, b_extra: int = 0, B: int = 32, seed: int = 4):
    """Plays two team envs on the same oracle-planner moves and random buoy actions (`b_extra` added
    to env b's robot actions) and asserts every output in OUTPUTS equal at every slot."""
    a, b = TeamEnv(a_cfg, num_envs=B, seed=seed), TeamEnv(b_cfg, num_envs=B, seed=seed)
    planner, g = OraclePlanner(a), torch.Generator().manual_seed(seed)
    ta, tb = a.reset(), b.reset()
    for slot in range(slots):
        planner(ta)
        buoys = (torch.rand(B, a_cfg.n_sensors, generator=g) < 0.1).long()
        ta.set(("sensors", "action"), buoys)
        tb.set(("robot", "action"), ta.get(("robot", "action")) + b_extra)
        tb.set(("sensors", "action"), buoys)
        na, nb = a.step(ta).get("next"), b.step(tb).get("next")
        for key in OUTPUTS:
            assert torch.equal(na.get(key), nb.get(key)), (key, slot)
        done = na.get("done")
        na.set("_reset", done), nb.set("_reset", done)
        ta, tb = a.reset(na).exclude("_reset"), b.reset(nb).exclude("_reset")


def cfg(**kw) -> EnvConfig:
    base = {"task": "muling", "channel": "distributed", "n_robots": 2, "n_targets": 4}
    return EnvConfig(**{**base, **kw}).validate()


def test_robots_that_do_not_send_leave_the_team_env_as_it_was():
    play_pair(cfg(), cfg(robots_send="aloha", robot_send_p=0.0), slots=300)  # ALOHA that never draws a send
    play_pair(cfg(), cfg(robots_send="learned"), slots=300)  # a learned sender whose send bit is 0


def test_a_learned_send_bit_moves_the_robot_as_its_move_does():
    env = TeamEnv(cfg(robots_send="learned"), num_envs=1, seed=0)
    td = env.reset()
    env.pos = torch.tensor([[[3, 3], [8, 3]]])
    td.set(("robot", "action"), torch.tensor([[UP + SEND, RIGHT]]))
    td.set(("sensors", "action"), torch.zeros(1, 9, dtype=torch.long))
    env.step(td)
    assert env.pos[0].tolist() == [[3, 4], [9, 3]]


def place(env, robots, targets):
    env.reset()
    env.pos = torch.tensor([robots])
    env.vessel = torch.tensor([(6, 11)])
    env.scenario.targets = torch.tensor([targets])
    env.scenario.active = torch.ones(1, len(targets), dtype=torch.bool)
    env.map = env.scenario.true_map(env.grid.cell_id(env.pos))
    return env._observe()


def step(env, td, moves, buoys=None):
    td.set(("robot", "action"), torch.tensor([moves]))
    td.set(("sensors", "action"), torch.zeros(1, 9, dtype=torch.long) if buoys is None else buoys)
    return env.step(td).get("next")


def test_a_lone_robot_message_brings_its_view_to_its_teammate():
    env = TeamEnv(cfg(robots_send="learned", eta=0.5), num_envs=1, seed=0)
    td = place(env, [(5, 0), (0, 10)], targets=[(5, 2), (11, 11), (11, 10), (10, 11)])
    out = step(env, td, [UP + SEND, RIGHT])  # slot 0 is a communication slot; robot 0 steps to (5, 1)
    belief = out.get(("robot", "observation"))[0, 1, 0]  # robot 1's belief [N, N], row = y
    assert belief[2, 5] == TARGET and belief[1, 4] == FREE  # robot 0's view from (5, 1)
    assert belief[3, 5] == UNKNOWN  # beyond that view
    ep = out.get("episode")
    assert ep.get("deliveries").item() == 1 and ep.get("collisions").item() == 0
    assert ep.get("robot_transmissions")[0].tolist() == [1, 0] and ep.get("robot_deliveries")[0].tolist() == [1, 0]


def test_two_transmissions_collide_robots_and_buoys_alike():
    env = TeamEnv(cfg(robots_send="learned", eta=0.5, sigma=0.0), num_envs=1, seed=0)
    td = place(env, [(5, 0), (0, 10)], targets=[(5, 2), (11, 11), (11, 10), (10, 11)])
    out = step(env, td, [UP + SEND, RIGHT + SEND])  # both robots: nothing delivered, each pays η
    assert out.get(("robot", "reward"))[0, :, 0].tolist() == [-0.5, -0.5]
    assert out.get(("robot", "observation"))[0, 1, 0, 2, 5] == UNKNOWN
    ep = out.get("episode")
    assert ep.get("collisions").item() == 1 and ep.get("deliveries").item() == 0 and ep.get("transmissions").item() == 2
    assert out.get(("sensors", "reward"))[0, :, 0].tolist() == [0.0] * 9  # the buoys were silent: no η
    for _ in range(4):  # on to the next communication slot (K_p = 5)
        out = step(env, out, [UP, LEFT])
    buoy = torch.zeros(1, 9, dtype=torch.long)
    buoy[0, 8] = 1  # the top-right block's buoy, beside robot 0's message
    out = step(env, out, [DOWN + SEND, RIGHT], buoys=buoy)
    assert out.get(("sensors", "reward"))[0, 8, 0] == -0.5 and out.get(("robot", "reward"))[0, 0, 0] == -0.5
    assert out.get(("robot", "observation"))[0, 1, 0, 11, 11] == UNKNOWN  # the buoy's block did not arrive
    assert out.get(("episode", "collisions")).item() == 2


def test_aloha_robots_send_at_their_rate_and_pay_nothing():
    env = TeamEnv(cfg(robots_send="aloha", robot_send_p=1.0, sigma=0.0), num_envs=64, seed=2)
    td = env.reset()
    for _ in range(5):  # one communication slot, both robots out: always a collision
        td.set(("robot", "action"), torch.full((64, 2), UP))
        td.set(("sensors", "action"), torch.zeros(64, 9, dtype=torch.long))
        td = env.step(td).get("next")
        assert (td.get(("robot", "reward")) >= 0).all()  # ALOHA's sends are not the robot's choice
    ep = td.get("episode")
    assert (ep.get("collisions") == 1).all() and (ep.get("robot_transmissions") == 1).all()
    env = TeamEnv(cfg(robots_send="aloha", robot_send_p=0.3), num_envs=4096, seed=2)
    td = env.reset()
    td.set(("robot", "action"), torch.full((4096, 2), UP))
    td.set(("sensors", "action"), torch.zeros(4096, 9, dtype=torch.long))
    rate = env.step(td).get(("next", "episode", "robot_transmissions")).float().mean().item()
    assert abs(rate - 0.3) < 0.03


@pytest.mark.parametrize("kwargs,key", [
    ({"robots_send": "sometimes", "n_robots": 2, "channel": "distributed"}, "env.robots_send='sometimes'"),
    ({"robots_send": "aloha", "channel": "distributed"}, "env.robots_send='aloha'.*one robot"),
    ({"robots_send": "learned", "n_robots": 2}, "env.robots_send='learned'.*collision"),
    ({"robots_send": "aloha", "n_robots": 2, "channel": "distributed", "robot_send_p": 1.5}, "env.robot_send_p=1.5"),
])
def test_robots_that_send_are_refused_where_the_model_has_none(kwargs, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.").replace(r"\.*", ".*")):
        EnvConfig.from_kwargs(**kwargs)


def test_a_sending_team_is_named_for_it_and_its_robots_learn_eight_actions():
    from cppomdp_rl.learners.dqn import greedy_policy

    c = compose_cfg("+experiment=nc_muling_2robots_sending", "budget=smoke")
    assert c.experiment == "nc_muling_2robots_sending" and c.env.robot_actions == 8
    assert compose_cfg("+experiment=djcc_muling_2robots_aloha", "budget=smoke").experiment == "djcc_muling_2robots_aloha"
    assert compose_cfg("+experiment=nc_muling_2robots", "env.robots_send=aloha", "budget=smoke").experiment \
        == "nc_muling_2robots_aloha"
    env = TeamEnv(c.env, num_envs=3)
    td = greedy_policy("robot", c.robot, c.env)(env.reset())
    assert td.get(("robot", "action_value")).shape == (3, 2, 8)
    env.rand_step(td)  # the env takes every one of the eight actions (its spec)


def test_news_is_a_view_that_a_teammate_gets_wrong():
    env = TeamEnv(cfg(robots_send="aloha"), num_envs=1, seed=0)
    place(env, [(5, 1), (0, 10)], targets=[(5, 2), (11, 11), (11, 10), (10, 11)])
    news = lambda: env.senders.news(env.belief, env.map, env.senders.views(env.pos), env._others)[0].tolist()  # noqa: E731
    assert news() == [True, False]  # robot 0 sees a target robot 1 has not; robot 1 sees empty cells only
    env.belief[0, 1] = env.map[0]  # robot 1 learns the true map
    assert news() == [False, False]
    env.belief[0, 0, 10 * 12 + 1] = TARGET  # robot 0 believes a target beside robot 1, which is not there
    assert news() == [False, True]


def test_the_evaluation_reports_how_often_robots_send_with_and_without_news():
    from cppomdp_rl.senders import make_sender
    from cppomdp_rl.training.evaluation import evaluate

    c = cfg(robots_send="aloha", robot_send_p=0.25)
    res = evaluate(c, "oracle", make_sender("silent", c), 1000, 500, seed=1)
    for key in ("robot_send_rate_with_news", "robot_send_rate_without_news"):  # ALOHA ignores its view
        assert abs(sum(res[key]) / 2 - 0.25) < 0.06, (key, res[key])  # ~1 000 slots with news: 4 sigma
    assert all(0 < s < 1 for s in res["robot_news_share"])
    sent, delivered = res["robot_transmissions_mean"], res["robot_deliveries_mean"]
    assert all(0 < d < t for d, t in zip(delivered, sent))  # the teammate's sends collide with some
