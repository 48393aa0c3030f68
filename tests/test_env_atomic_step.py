"""A step with a bad action is rejected before anything changes, the same way on both backends.

Before the fix a rejected step had already moved the robot on the fused step, the tensor step read
robot action -1 as "down" and block -1 as block 8, and the distributed channel took 2 or 2.7 as
silence. Now every action is checked (dtype, shape, range) before either backend runs.
"""

from __future__ import annotations

import re

import pytest
import torch
from tensordict import TensorDict

from _helpers import TASK_CHANNELS, make_env, snapshot
from cppomdp_rl.envs.sensor_decision_env import SensorDecisionEnv
from cppomdp_rl.planners import RandomRobot

BACKENDS = ("torch", "fused")
ROBOT, SENSORS = ("robot", "action"), ("sensors", "action")


def bad_actions(channel: str, B: int, G: int) -> list[tuple[tuple, torch.Tensor, str]]:
    """(key, action, what the error says) for every kind of bad action of that channel."""
    n = {"centralized": 9, "distributed": 2, "oracle": 1}[channel]
    cases = [
        (ROBOT, torch.full((B,), -1), "out of range"), (ROBOT, torch.full((B,), 4), "out of range"),
        (ROBOT, torch.ones(B), "dtype"), (ROBOT, torch.ones(B, dtype=torch.bool), "dtype"),
        (ROBOT, torch.zeros(B, 1, dtype=torch.long), "shape"),
        (SENSORS, torch.full((B, G), -1), "out of range"), (SENSORS, torch.full((B, G), n), "out of range"),
        (SENSORS, torch.zeros(B, G), "dtype"), (SENSORS, torch.zeros(B, dtype=torch.long), "shape"),
    ]
    if channel == "distributed":
        cases.append((SENSORS, torch.full((B, G), 2.7), "dtype"))
    return cases


def state(env) -> dict:
    s = snapshot(env)
    s["rng"] = env.rng.get_state()
    s.update({f"heat_{k}": v for k, v in env.heatmaps().items()})
    return s


def assert_same_state(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for k in a:
        assert torch.equal(a[k], b[k]), f"{k} changed"


def valid(env, td, gen):
    td = td.clone()
    td[ROBOT] = torch.randint(4, (env.B,), generator=gen)
    td[SENSORS] = torch.randint(env.cfg.sensor_actions, (env.B, env.G), generator=gen)
    return td


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_a_rejected_step_changes_nothing(task, channel, backend):
    env, twin = (make_env(task, channel, B=6, seed=3, backend=backend) for _ in range(2))
    gen = torch.Generator().manual_seed(1)
    td, td_twin = env.reset(), twin.reset()
    for _ in range(7):  # past a communication slot and a drift: a state worth disturbing
        action = valid(env, td, gen)
        _, td = env.step_and_maybe_reset(action)
        _, td_twin = twin.step_and_maybe_reset(action)
    for key, action, what in bad_actions(channel, env.B, env.G):
        before = state(env)
        with pytest.raises(ValueError, match=re.escape(str(key)) + ".*" + what):
            env.step(with_action(env, key, action, gen))
        assert_same_state(state(env), before)
    # and the next valid step is the one the untouched twin takes
    action = valid(env, td, gen)
    got, want = env.step(action.clone()), twin.step(action.clone())
    for k in want.keys(include_nested=True, leaves_only=True):
        assert torch.equal(got.get(k), want.get(k)), k
    assert_same_state(state(env), state(twin))


def with_action(env, key, action, gen) -> TensorDict:
    """Valid actions but `action` under `key`; the groups have batch [B] so any shape can be set."""
    B = env.B
    acts = {ROBOT: torch.randint(4, (B,), generator=gen),
            SENSORS: torch.randint(env.cfg.sensor_actions, (B, env.G), generator=gen), key: action}
    return TensorDict({g: TensorDict({"action": acts[(g, "action")]}, batch_size=[B]) for g in ("robot", "sensors")},
                      batch_size=[B])


@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_both_backends_reject_the_same_actions_with_the_same_message(task, channel):
    envs = {b: make_env(task, channel, B=4, seed=0, backend=b) for b in BACKENDS}
    for e in envs.values():
        e.reset()
    for key, action, _ in bad_actions(channel, 4, envs["torch"].G):
        messages = {}
        for b, env in envs.items():
            with pytest.raises(ValueError) as e:
                env.step(with_action(env, key, action, torch.Generator().manual_seed(2)))
            messages[b] = str(e.value)
        assert messages["torch"] == messages["fused"], messages


def test_the_sensor_decision_env_checks_before_its_window_starts():
    env = SensorDecisionEnv(make_env("muling", "distributed", B=3, seed=0), RandomRobot(seed=0))
    td = env.reset()
    inner = env.env
    before, slots = state(inner), env.slots
    td[SENSORS] = torch.full((3, inner.G), 2)
    with pytest.raises(ValueError, match=re.escape(str(SENSORS)) + ".*out of range"):
        env.step(td)
    assert env.slots == slots
    assert_same_state(state(inner), before)
