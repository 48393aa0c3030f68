"""Partial resets, seeding and configuration errors."""

from __future__ import annotations

import pytest
import torch
from torchrl.envs.utils import step_mdp

from _helpers import TASKS, TASK_CHANNELS, UNKNOWN, make_env, rand_actions, snapshot
from cppomdp_rl import CPPOMDPEnv, EnvConfig


def advance(env, td, n, gen):
    for _ in range(n):
        td.update(rand_actions(env, gen))
        td = step_mdp(env.step(td))
    return td


@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_partial_reset_touches_only_masked_rows(task, channel):
    B = 6
    env = make_env(task, channel, B=B, seed=11)
    gen = torch.Generator().manual_seed(0)
    td = advance(env, env.reset(), 7, gen)  # slot 7: mid-window, after one drift
    before, obs_before = snapshot(env), td.clone()
    mask = torch.tensor([False, True, False, False, True, False])
    td.set("_reset", mask[:, None])
    out = env.reset(td)
    after = snapshot(env)
    keep = ~mask
    for key in before:
        assert (after[key][keep] == before[key][keep]).all(), key
    # Every observation/flag of an unmasked row is what it was.
    for key in out.exclude("_reset").keys(include_nested=True, leaves_only=True):
        assert (out.get(key)[keep] == obs_before.get(key)[keep]).all(), key
    # The masked rows start afresh.
    assert (after["k"][mask] == 0).all() and (out["slot"][mask] == 0).all()
    assert (after["pos"][mask, 1] == 0).all() and (after["vessel"][mask, 1] == env.cfg.N - 1).all()
    assert (out["episode", "return"][mask] == 0).all() and (out["episode", "deliveries"][mask] == 0).all()
    if channel != "oracle":
        assert (after["belief"][mask] == UNKNOWN).sum(-1).min() >= env.cfg.N**2 - 5  # FOV only
        assert (before["belief"][mask] != UNKNOWN).sum(-1).min() > 5  # there was something to forget
    assert not out["done"].any()


@pytest.mark.parametrize("task,channel", [("debris", "centralized"), ("muling", "distributed")])
def test_outputs_already_returned_are_never_written(task, channel):
    """The belief/AoI live in the observation buffer and a partial reset skips TorchRL's in-place
    masked merge: a transition a caller holds (e.g. a trajectory's terminal observation) must stay
    exactly what it was through later steps and resets."""
    B = 6
    env = make_env(task, channel, B=B, seed=4)
    gen = torch.Generator().manual_seed(2)
    td = advance(env, env.reset(), 3, gen)
    held = env.step(td.update(rand_actions(env, gen)))  # (o, a, o') the caller keeps
    copy = held.clone()
    nxt = advance(env, step_mdp(held), 2, gen)
    nxt.set("_reset", torch.tensor([True, False, True, False, False, True])[:, None])
    nxt = env.reset(nxt)
    advance(env, nxt, 4, gen)
    for key in copy.keys(include_nested=True, leaves_only=True):
        assert (held.get(key) == copy.get(key)).all(), key


def test_partial_reset_of_done_rows_via_step_and_maybe_reset():
    env = make_env("muling", "distributed", B=4, seed=3, K=10, K_p=5)
    gen = torch.Generator().manual_seed(1)
    td = env.reset()
    for t in range(10):
        td.update(rand_actions(env, gen))
        if t == 9:
            before = snapshot(env)
        stepped, td = env.step_and_maybe_reset(td)
    assert stepped["next", "truncated"].all()  # all rows hit K together, and were all reset
    assert (td["slot"] == 0).all() and not td["done"].any()
    assert (env.k == 0).all() and not (env.pos == before["pos"]).all()


@pytest.mark.parametrize("task,channel", [("debris", "centralized"), ("muling", "distributed"), ("debris", "oracle")])
def test_same_seed_same_trajectory(task, channel):
    def trajectory(seed):
        env = make_env(task, channel, B=5, seed=seed, K=15)  # K=15: auto-resets draw from the rng too
        gen = torch.Generator().manual_seed(123)
        td, steps = env.reset(), []
        for _ in range(40):
            td.update(rand_actions(env, gen))
            stepped, td = env.step_and_maybe_reset(td)
            steps.append(stepped.clone())
        return torch.stack(steps, 1)

    a, b, c = trajectory(7), trajectory(7), trajectory(8)
    assert (a == b).all()
    assert not (a["robot", "observation"] == c["robot", "observation"]).all()


def test_set_seed_reproduces():
    env = make_env("debris", "centralized", B=8, seed=0)
    env.set_seed(42)
    td1, s1 = env.reset(), snapshot(env)
    env.reset()
    env.set_seed(42)
    td2, s2 = env.reset(), snapshot(env)
    for key in s1:
        assert (s1[key] == s2[key]).all(), key
    assert (td1["robot", "observation"] == td2["robot", "observation"]).all()


@pytest.mark.parametrize("task", TASKS)
def test_different_seeds_differ(task):
    s = []
    for seed in range(3):
        env = make_env(task, "centralized", B=8, seed=seed)
        env.reset()
        s.append(snapshot(env))
    key = "openings" if task == "debris" else "targets"
    for i in range(3):
        for j in range(i + 1, 3):
            assert not (s[i]["pos"] == s[j]["pos"]).all()
            assert not (s[i]["vessel"] == s[j]["vessel"]).all()
            assert not (s[i][key] == s[j][key]).all()


def test_reset_draws_uniform_starts():
    env = make_env("muling", "centralized", B=2000, seed=0)
    env.reset()
    N = env.cfg.N
    for col in (env.pos[:, 0], env.vessel[:, 0], env.scenario.targets[..., 0].flatten(), env.scenario.targets[..., 1].flatten()):
        counts = torch.bincount(col, minlength=N).float()
        assert counts.numel() == N and (counts > 0.7 * col.numel() / N).all()


@pytest.mark.parametrize("kwargs,key", [
    (dict(N=13), "N"),
    (dict(N=6, task="debris"), "N"),  # walls {2,3}, {3,4}, {4,5} would overlap
    (dict(K_p=0), "K_p"),
    (dict(K=10, K_p=11), "K_p"),
    (dict(eta=-1), "eta"),
    (dict(task="foo"), "task"),
    (dict(channel="bar"), "channel"),
    (dict(channel="distributed", G=8), "G"),
    (dict(sigma_schedule="up"), "sigma_schedule"),
    (dict(K=300), "K"),
    (dict(v_l=-1.0), "v_l"),
    (dict(rho=0.0), "rho"),
    (dict(n_targets=9), "n_targets"),
    (dict(n_robots=13), "n_robots"),
])
def test_config_errors_name_the_key(kwargs, key):
    with pytest.raises(ValueError, match=rf"\benv\.{key}="):
        CPPOMDPEnv(num_envs=2, **kwargs)
    with pytest.raises(ValueError, match=rf"\benv\.{key}="):
        CPPOMDPEnv(config=EnvConfig(**kwargs), num_envs=2)


def test_unknown_kwarg_is_named():
    with pytest.raises(ValueError, match="foo"):
        CPPOMDPEnv(num_envs=2, foo=1)


def test_bad_num_envs_and_mixed_config():
    with pytest.raises(ValueError, match="num_envs"):
        CPPOMDPEnv(num_envs=0)
    with pytest.raises(ValueError, match="not both"):
        CPPOMDPEnv(config=EnvConfig(), N=9)


def test_valid_configs_build():
    for kw in (dict(N=9, task="debris"), dict(N=9, task="muling", channel="distributed"), dict(N=12, K=20, K_p=20)):
        env = CPPOMDPEnv(num_envs=2, **kw)
        assert env.reset()["robot", "observation"].shape == (2, 4, kw["N"], kw["N"])
