"""Specs, shapes, dtypes and done/truncation semantics of CPPOMDPEnv (docstring of cppomdp_env.py)."""

from __future__ import annotations

import pytest
import torch
from torchrl.envs.utils import check_env_specs

from _helpers import TASKS, TASK_CHANNELS, UNKNOWN, block_cells_ref, do_step, make_env

B, T = 3, 12


@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_check_env_specs(task, channel):
    env = make_env(task, channel, B=B, seed=1)
    check_env_specs(env, seed=3)


@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_rollout_shapes_dtypes(task, channel):
    env = make_env(task, channel, B=B, seed=2)
    N, G, K_p = env.cfg.N, env.G, env.cfg.K_p
    assert G == (9 if channel == "distributed" else 1)
    td = env.rollout(T, break_when_any_done=False)
    assert td.batch_size == torch.Size([B, T])

    expected = {
        ("robot", "observation"): (torch.uint8, (4, N, N)),
        ("robot", "action"): (torch.long, ()),
        ("sensors", "observation"): (torch.uint8, (G, 5, N, N)),
        ("sensors", "comm_slot"): (torch.bool, (G, 1)),
        ("sensors", "action"): (torch.long, (G,)),
        ("next", "robot", "reward"): (torch.float32, (1,)),
        ("next", "sensors", "reward"): (torch.float32, (G, 1)),
        "slot": (torch.long, (1,)),
        ("episode", "n_step"): (torch.long, (1,)),
        ("episode", "success"): (torch.bool, (1,)),
        ("episode", "return"): (torch.float32, (1,)),
        ("episode", "transmissions"): (torch.long, (1,)),
        ("episode", "collisions"): (torch.long, (1,)),
        ("episode", "deliveries"): (torch.long, (1,)),
        "done": (torch.bool, (1,)),
        "terminated": (torch.bool, (1,)),
        "truncated": (torch.bool, (1,)),
    }
    for key, (dtype, shape) in expected.items():
        v = td.get(key)
        assert v.dtype == dtype, key
        assert v.shape == (B, T, *shape), key
        if key[0] != "next":
            nv = td.get(("next", *((key,) if isinstance(key, str) else key)), None)
            if nv is not None and "action" not in key:
                assert nv.dtype == dtype and nv.shape == v.shape, key

    # Actions in range.
    assert ((td["robot", "action"] >= 0) & (td["robot", "action"] < 4)).all()
    sa = td["sensors", "action"]
    assert ((sa >= 0) & (sa < env.cfg.sensor_actions)).all()

    # Observation contents: value ranges, one-hot channels, comm flag.
    for obs in (td["robot", "observation"], td["next", "robot", "observation"]):
        assert int(obs[..., 0, :, :].max()) <= 3
        assert int(obs[..., 1, :, :].max()) <= env.cfg.aoi_max
        assert (obs[..., 2, :, :].flatten(-2).sum(-1) == 1).all()
        assert (obs[..., 3, :, :].flatten(-2).sum(-1) == 1).all()
        assert (obs[..., 3, N - 1, :].sum(-1) == 1).all()  # the vessel is on the top row
    slot = td["slot"]
    assert (slot[:, :, 0] == torch.arange(T)).all()  # no episode ends within T < K slots
    assert (td["sensors", "comm_slot"] == (slot % K_p == 0)[:, :, None, :]).all()
    # Every sensor sees the robot's 4 channels.
    so = td["sensors", "observation"]
    assert (so[:, :, :, :4] == td["robot", "observation"][:, :, None]).all()
    # Last robot observation matches the env state.
    last = td["next", "robot", "observation"][:, -1]
    assert (last[:, 0].flatten(1) == env.belief).all()
    assert (last[:, 1].flatten(1) == env.aoi).all()
    assert (last[:, 2].flatten(1).argmax(-1) == env.grid.cell_id(env.pos)).all()
    assert (last[:, 3].flatten(1).argmax(-1) == env.grid.cell_id(env.vessel)).all()
    # The sensors' own view: the whole true map (centralized/oracle) or block g only (distributed).
    view = td["next", "sensors", "observation"][:, -1, :, 4].flatten(-2)  # [B, G, N*N]
    if channel == "distributed":
        for g in range(G):
            inside = block_cells_ref(g, N)
            assert (view[:, g, inside] == env.map[:, inside]).all()
            assert (view[:, g, ~inside] == UNKNOWN).all()
    else:
        assert (view[:, 0] == env.map).all()


@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_root_done_keys(task, channel):
    env = make_env(task, channel, B=B, seed=3, K=10)
    assert sorted(env.done_keys) == ["done", "terminated", "truncated"]
    assert env.reset_keys == ["_reset"]
    td = env.rollout(25, break_when_any_done=False)
    for sub in ("robot", "sensors", "episode"):
        for k in ("done", "terminated", "truncated"):
            assert k not in td[sub].keys() and k not in td["next", sub].keys()
    nd, nt, ntr = td["next", "done"], td["next", "terminated"], td["next", "truncated"]
    assert (nd == (nt | ntr)).all()
    assert ntr.any()  # K=10 with random moves: nobody reaches the top of a 12-row map
    # After a done slot the rollout auto-resets: the next root observation is slot 0.
    done_t = nd[..., 0]
    assert (td["slot"][:, 1:][done_t[:, :-1]] == 0).all()
    assert (td["slot"][:, 1:][~done_t[:, :-1]] == td["next", "slot"][:, :-1][~done_t[:, :-1]]).all()


@pytest.mark.parametrize("task,channel", [("debris", "centralized"), ("muling", "distributed")])
def test_torchrl_checks_pass_and_change_nothing(task, channel):
    """The env skips TorchRL's output completion and done-after-reset check (its outputs are complete
    by construction); with run_type_checks they run, must pass, and give the same rollout."""
    rollouts = []
    for checks in (False, True):
        env = make_env(task, channel, B=B, seed=6, K=10)
        env.run_type_checks = checks
        torch.manual_seed(0)  # the rollout's random actions
        rollouts.append(env.rollout(25, break_when_any_done=False))
    assert rollouts[0]["next", "truncated"].any()  # partial resets happened
    for key in rollouts[0].keys(include_nested=True, leaves_only=True):
        assert torch.equal(rollouts[0].get(key), rollouts[1].get(key)), key


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("K", [7, 10])
def test_truncates_at_K(task, K):
    # The robot starts on row 0 and the vessel is on row N-1 = 11: with K < 11 no episode can end
    # before the K-th slot, so every row truncates exactly there.
    env = make_env(task, "centralized", B=5, seed=K, K=K, K_p=5)
    td = env.rollout(3 * K, break_when_any_done=True)
    assert td.batch_size[1] == K
    nxt = td["next"]
    assert not nxt["done"][:, :-1].any()
    assert nxt["truncated"][:, -1].all() and nxt["done"][:, -1].all()
    assert not nxt["terminated"].any()
    assert (nxt["episode", "n_step"][:, -1] == K).all()
    assert (nxt["episode", "n_step"][:, :, 0] == torch.arange(1, K + 1)).all()
    assert not nxt["episode", "success"].any()


def test_success_is_terminated_not_truncated():
    """Reaching the vessel on the K-th slot terminates: it is not a truncation."""
    env = make_env("debris", "centralized", B=1, seed=0, K=5, K_p=5)
    td = env.reset()
    env.pos = torch.tensor([[3, 11]])
    env.vessel = torch.tensor([[4, 11]])
    for _ in range(4):  # waste 4 slots: moving up from the top row leaves the robot in place
        _, td = do_step(env, td, 2)
    out, td = do_step(env, td, 0)
    n = out["next"]
    assert n["terminated"].all() and not n["truncated"].any() and n["done"].all()
    assert n["episode", "n_step"].item() == 5 and n["episode", "success"].all()


@pytest.mark.parametrize("task,channel", [("debris", "centralized"), ("muling", "distributed"), ("muling", "oracle")])
def test_done_rows_stay_frozen(task, channel):
    """Docstring: rows stepped after they are done stay frozen (no reward, no counters) until reset."""
    env = make_env(task, channel, B=3, seed=4, K=6, K_p=3)
    td = env.reset()
    gen = torch.Generator().manual_seed(0)
    for _ in range(6):
        _, td = do_step(env, td, torch.randint(4, (3,), generator=gen),
                        torch.randint(env.cfg.sensor_actions, (3, env.G), generator=gen))
    assert td["done"].all()
    frozen = td.exclude("robot", "sensors").clone()
    obs = td["robot", "observation"].clone()
    sobs = td["sensors", "observation"].clone()
    for _ in range(4):
        talk = torch.full((3, env.G), env.cfg.sensor_actions - 1)  # the last valid action (oracle: its only one)
        out, td = do_step(env, td, torch.randint(4, (3,), generator=gen), talk)
        assert (out["next", "robot", "reward"] == 0).all()
        assert (out["next", "sensors", "reward"] == 0).all()
        assert (td["robot", "observation"] == obs).all()
        assert (td["sensors", "observation"] == sobs).all()
        assert (td.exclude("robot", "sensors") == frozen).all()
