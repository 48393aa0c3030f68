"""Heuristic senders (RC, CC, round robin, max-age, ALOHA) and the oracle planner."""

from __future__ import annotations

import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictSequential
from torchrl.envs.utils import step_mdp

from _helpers import TASKS, block_of, make_env
from cppomdp_rl import EnvConfig
from cppomdp_rl.planners import OraclePlanner, RandomRobot, distance_fields
from cppomdp_rl.senders import SENDERS, make_sender

N, C = 12, 9


def sensor_td(positions=None, aoi=None, slot=None, G=1):
    """A sensors' input tensordict with the robot at `positions` [(x, y)] and the given AoI maps."""
    B = len(positions) if positions is not None else len(aoi)
    obs = torch.zeros(B, G, 5, N, N, dtype=torch.uint8)
    if positions is not None:
        for b, (x, y) in enumerate(positions):
            obs[b, :, 2, y, x] = 1
    if aoi is not None:
        obs[:, :, 1] = torch.as_tensor(aoi, dtype=torch.uint8)[:, None]
    slot = torch.zeros(B, 1, dtype=torch.long) if slot is None else torch.as_tensor(slot).reshape(B, 1)
    return TensorDict({"sensors": TensorDict({"observation": obs}, batch_size=[B, G]), "slot": slot}, batch_size=[B])


def chosen(sender, td):
    return sender(td)["sensors", "action"]


# ----------------------------------------------------------------------------- CC
def test_closest_block_hand_positions():
    cc = make_sender("closest", EnvConfig(channel="centralized"))
    # centres at x, y in {1.5, 5.5, 9.5}
    cases = {(0, 0): 0, (11, 11): 8, (5, 5): 4, (6, 2): 1, (2, 10): 6, (3, 4): 3, (8, 3): 2, (11, 0): 2, (7, 8): 7}
    got = chosen(cc, sensor_td(list(cases)))
    assert got.shape == (len(cases), 1)
    assert got[:, 0].tolist() == list(cases.values())


def test_closest_block_everywhere_is_nearest_centre():
    cc = make_sender("closest", EnvConfig(channel="centralized"))
    cells = [(x, y) for y in range(N) for x in range(N)]
    got = chosen(cc, sensor_td(cells))[:, 0]
    centres = [((c % 3) * 4 + 1.5, (c // 3) * 4 + 1.5) for c in range(C)]
    for (x, y), g in zip(cells, got.tolist()):
        d = [(x - cx) ** 2 + (y - cy) ** 2 for cx, cy in centres]
        assert g == d.index(min(d)) == block_of(x, y, N)


def test_closest_block_reads_env_observation():
    env = make_env("debris", "centralized", B=16, seed=0)
    td = env.reset()
    cc = make_sender("closest", env.cfg)
    gen = torch.Generator().manual_seed(0)
    for _ in range(20):
        td = cc(td)
        td.set(("robot", "action"), torch.randint(4, (16,), generator=gen))
        blocks = [block_of(x, y, N) for x, y in env.pos.tolist()]
        assert td["sensors", "action"][:, 0].tolist() == blocks
        td = step_mdp(env.step(td))


# ----------------------------------------------------------------------------- RC, round robin, max age
def test_random_block_covers_all_blocks_uniformly():
    rc = make_sender("random", EnvConfig(channel="centralized"), seed=3)
    draws = torch.cat([chosen(rc, sensor_td([(0, 0)] * 300))[:, 0] for _ in range(6)])
    counts = torch.bincount(draws, minlength=C)
    assert counts.numel() == C and (counts > 0).all()
    assert (counts > 120).all() and (counts < 280).all()  # 1800 draws: 200 expected each
    again = torch.cat([chosen(make_sender("random", EnvConfig(), seed=3), sensor_td([(0, 0)] * 300))[:, 0]])
    assert (again == draws[:300]).all()  # seeded


def test_round_robin_cycles():
    rr = make_sender("round_robin", EnvConfig(channel="centralized", K_p=5))
    slots = torch.arange(0, 5 * 2 * C, 5)
    got = chosen(rr, sensor_td([(0, 0)] * len(slots), slot=slots))[:, 0]
    assert got.tolist() == list(range(C)) * 2
    # within a window the choice does not change
    got = chosen(rr, sensor_td([(0, 0)] * 5, slot=torch.arange(10, 15)))[:, 0]
    assert got.tolist() == [2] * 5


def test_max_age_picks_oldest_block():
    ms = make_sender("max_age", EnvConfig(channel="centralized"))
    aoi = torch.zeros(3, N, N)
    aoi[0, 4:8, 8:12] = 50   # block 5
    aoi[1, 8:12, 0:4] = 3    # block 6 ...
    aoi[1, 0, 0] = 40        # ... beats block 0 (one old cell, mean 2.5 < 3)
    aoi[2] = 7               # all equal: lowest index
    got = chosen(ms, sensor_td([(0, 0)] * 3, aoi=aoi))[:, 0]
    assert got.tolist() == [5, 6, 0]


def test_max_age_on_env_avoids_known_blocks():
    env = make_env("muling", "centralized", B=8, seed=1)
    td = env.reset()
    ms = make_sender("max_age", env.cfg)
    for _ in range(3 * env.cfg.K_p):
        td = ms(td)
        td.set(("robot", "action"), torch.full((8,), 2))
        if env.k[0] % env.cfg.K_p == 0:
            a = td["sensors", "action"][:, 0]
            age = env.aoi.view(8, N, N).float()
            mean = torch.stack([age[:, (c // 3) * 4:(c // 3) * 4 + 4, (c % 3) * 4:(c % 3) * 4 + 4].mean((1, 2)) for c in range(C)], 1)
            assert (mean.gather(1, a[:, None])[:, 0] == mean.max(1).values).all()
        td = step_mdp(env.step(td))


# ----------------------------------------------------------------------------- ALOHA / distributed
def test_aloha_rate():
    cfg = EnvConfig(channel="distributed")
    aloha = make_sender("aloha", cfg, seed=0)
    acts = torch.cat([chosen(aloha, sensor_td([(0, 0)] * 1000, G=9)) for _ in range(3)])
    assert acts.shape == (3000, 9) and set(acts.unique().tolist()) <= {0, 1}
    assert abs(acts.float().mean().item() - 1 / 9) < 0.01
    assert abs(chosen(make_sender("aloha", cfg, p=0.5), sensor_td([(0, 0)] * 2000, G=9)).float().mean().item() - 0.5) < 0.02
    with pytest.raises(ValueError, match="distributed"):
        make_sender("aloha", EnvConfig(channel="centralized"))


def test_aloha_on_env_collides_sometimes():
    env = make_env("muling", "distributed", B=64, seed=0, K=20)
    policy = TensorDictSequential(RandomRobot(seed=0), make_sender("aloha", env.cfg, seed=1))
    td = env.rollout(20, policy, break_when_any_done=False)
    last = td["next", "episode"][:, -1]
    assert (last["collisions"] > 0).any() and (last["deliveries"] > 0).any()
    assert (last["collisions"] + last["deliveries"] <= 4).all()  # 4 comm slots in 20


@pytest.mark.parametrize("name", ["closest", "random", "round_robin", "max_age"])
def test_block_chooser_never_collides_on_distributed(name):
    env = make_env("debris", "distributed", B=16, seed=2, K=20)
    sender = make_sender(name, env.cfg, seed=4)
    policy = TensorDictSequential(RandomRobot(seed=0), sender)
    td = env.rollout(20, policy, break_when_any_done=False)
    a = td["sensors", "action"]
    assert (a.sum(-1) == 1).all()  # exactly one buoy transmits, every slot
    last = td["next", "episode"][:, -1]
    assert (last["collisions"] == 0).all()
    assert (last["deliveries"] == 4).all() and (last["transmissions"] == 4).all()
    assert (td["next", "sensors", "reward"] >= 0).all()


def test_unknown_sender_and_oracle_channel():
    with pytest.raises(ValueError, match="sender"):
        make_sender("nope", EnvConfig())
    with pytest.raises(ValueError, match="oracle"):
        make_sender("closest", EnvConfig(channel="oracle"))
    assert set(SENDERS) >= {"random", "closest", "round_robin", "max_age", "aloha", "silent"}


# ----------------------------------------------------------------------------- oracle planner
def test_distance_fields_bfs():
    free = torch.ones(1, 4, 4, dtype=torch.bool)
    free[0, 1, 0:3] = False  # a wall on row 1, open at x = 3
    d = distance_fields(free, torch.tensor([0]))  # goal (0, 0)
    assert d[0, 0].tolist() == [0, 1, 2, 3]
    assert d[0, 2, 0].item() == 3 + 1 + 1 + 3  # around through (3, 1)
    assert d[0, 1, 0].item() >= 10_000  # obstacles are unreachable


def planner_action(env) -> int:
    td = env.reset() if env.obs is None else TensorDict({}, batch_size=[env.B])
    return int(OraclePlanner(env)(td)["robot", "action"][0])


def test_oracle_planner_prefers_the_vessels_row_among_equally_short_moves():
    from _helpers import set_muling

    env = make_env("muling", "oracle", B=1, seed=0)
    env.reset()
    env.pos = torch.tensor([[3, 3]])
    set_muling(env, [[[6, 7], [0, 0]]], [[True, False]])  # up-right of the robot: right and up are equally short
    up = 2  # MOVES: right, left, up (y + 1, toward the vessel's row N - 1), down
    assert planner_action(env) == up
    set_muling(env, [[[6, 1], [0, 0]]], [[True, False]])  # down-right: right is as short as down, and not farther
    assert planner_action(env) == 0


def test_oracle_planner_stays_at_its_goal_with_a_blocked_move():
    from _helpers import set_muling

    env = make_env("muling", "oracle", B=1, seed=0)
    env.reset()
    N = env.cfg.N
    env.pos = env.vessel.clone()  # the last target drifted onto the robot at the vessel: it is visited
    set_muling(env, [[[0, 0], [1, 0]]], [[False, False]])
    assert int(env.vessel[0, 1]) == N - 1
    a = planner_action(env)
    assert a == 2, "at the vessel the planner should push against the top edge (and succeed), not step away"
    env.step(TensorDict({("robot", "action"): torch.tensor([a]), ("sensors", "action"): torch.zeros(1, 1, dtype=torch.long)},
                        batch_size=[1]))
    assert bool(env.terminated[0]), "staying at the vessel with every target visited ends the episode"


def run_episodes(env, robot, sender):
    td = env.reset()
    policy = TensorDictSequential(robot, sender)
    for _ in range(env.cfg.K):
        td = step_mdp(env.step(policy(td)))  # no reset: finished rows stay frozen
        if td["done"].all():
            break
    return env.k.clone(), env.terminated.clone()


@pytest.mark.parametrize("task", TASKS)
def test_oracle_planner_beats_random_robot(task):
    B = 24
    env = make_env(task, "centralized", B=B, seed=6)
    n_plan, ok_plan = run_episodes(env, OraclePlanner(env), make_sender("closest", env.cfg))
    assert ok_plan.all(), n_plan
    assert n_plan.float().median() <= 40 and n_plan.max() < env.cfg.K

    env = make_env(task, "centralized", B=B, seed=6)
    n_rand, ok_rand = run_episodes(env, RandomRobot(seed=0), make_sender("closest", env.cfg))
    assert ok_rand.float().mean() < 0.5
    assert n_rand.float().median() == env.cfg.K
    assert n_plan.float().median() < 0.5 * n_rand.float().median()


def test_comm_slots_only_runs_the_sender_on_comm_slot_grids_and_matches_it_there():
    from cppomdp_rl import CPPOMDPEnv
    from cppomdp_rl.senders import ClosestBlock
    from cppomdp_rl.senders.base import CommSlotsOnly

    env = CPPOMDPEnv(task="muling", channel="centralized", num_envs=16, seed=3)
    td = env.reset()
    for _ in range(3):  # desynchronise: some grids restart
        td.update(env.full_action_spec.rand())
        _, td = env.step_and_maybe_reset(td)
    td.set(("sensors", "comm_slot"), (torch.arange(16) % 2 == 0)[:, None, None].expand(16, 1, 1))
    calls = []

    class Counting(ClosestBlock):
        def choose(self, robot_obs, slot):
            calls.append(robot_obs.shape[0])
            return super().choose(robot_obs, slot)

    full = ClosestBlock(env.cfg)(td.clone()).get(("sensors", "action"))
    out = CommSlotsOnly(Counting(env.cfg))(td.clone()).get(("sensors", "action"))
    assert calls == [8]
    assert torch.equal(out[::2], full[::2]) and bool((out[1::2] == 0).all())
