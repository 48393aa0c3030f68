"""The fused C++ step (envs/fused/step.cpp) against the tensor step: the same trajectories, bit for bit.

Every other env test runs on the default backend ('auto', the fused step on the CPU); this file
ties it to the tensor step, which is the reference written op for op after SPEC.md.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from _helpers import TASK_CHANNELS
from cppomdp_rl import CPPOMDPEnv
from cppomdp_rl.envs import fused

OPTIONS = {
    "spec": {},
    "all_extras": {"retreat_penalty": True, "sigma_schedule": "progress", "targets_left_in_obs": True},
    "chi_executed": {"chi_move": "executed", "retreat_penalty": True},
    # N = 9: the runtime-N path of step.cpp (N = 12 is compiled as a constant)
    "small": {"N": 9, "robot_cell_stays_free": False, "K": 30, "K_p": 3, "aoi_cap": 7, "eta": 0.5, "v_l": 2.0},
}


def trajectory(backend: str, task: str, channel: str, steps: int = 150, B: int = 24, edges: bool = False, **kw):
    """Outputs of `steps` slots of step_and_maybe_reset under a fixed random policy (resets included).

    `edges`: the cases random moves rarely reach, on purpose. Grid b always moves in direction
    b mod 4, so that it pushes against a border or a wall slot after slot and its episode runs to the
    last slot K; DJCC buoys all talk (a collision every slot) on a third of the grids, exactly one
    talks on another third, none on the rest."""
    env = CPPOMDPEnv(task=task, channel=channel, num_envs=B, seed=5, backend=backend, record_heatmaps=True, **kw)
    assert env.backend == backend
    gen = torch.Generator().manual_seed(9)
    td, outs = env.reset(), []
    for _ in range(steps):
        td["robot", "action"] = torch.arange(B) % 4 if edges else torch.randint(4, (B,), generator=gen)
        if channel == "distributed" and edges:
            talk = torch.zeros(B, env.G, dtype=torch.long)
            talk[: B // 3] = 1
            talk[B // 3: 2 * B // 3, 0] = 1
            td["sensors", "action"] = talk
        elif channel == "distributed":  # sparse talk, so that single deliveries and collisions both happen
            td["sensors", "action"] = (torch.rand(B, env.G, generator=gen) < 0.12).long()
        else:
            td["sensors", "action"] = torch.randint(env.cfg.sensor_actions, (B, env.G), generator=gen)
        nxt, td = env.step_and_maybe_reset(td)
        outs.append(nxt.clone())
    return outs, env.heatmaps(), env


@pytest.mark.parametrize("edges", [False, True], ids=["random", "edges"])
@pytest.mark.parametrize("option", sorted(OPTIONS))
@pytest.mark.parametrize("task,channel", TASK_CHANNELS)
def test_fused_step_equals_tensor_step(task, channel, option, edges):
    kw = dict(OPTIONS[option])
    if option == "small" and task == "muling":
        kw["n_targets"] = 1
    ref, ref_heat, ref_env = trajectory("torch", task, channel, edges=edges, **kw)
    got, got_heat, got_env = trajectory("fused", task, channel, edges=edges, **kw)
    for t, (a, b) in enumerate(zip(ref, got)):
        for key in a.keys(include_nested=True, leaves_only=True):
            assert torch.equal(a.get(key), b.get(key)), f"slot {t}: {key} differs"
    for key in ref_heat:
        assert torch.equal(ref_heat[key], got_heat[key]), key
    for key in ("pos", "vessel", "map", "window_collided"):
        assert torch.equal(getattr(ref_env, key), getattr(got_env, key)), key
    # The comparison has power: episodes ended (by success or by K), and the channel delivered.
    done = torch.stack([o["next", "done"] for o in ref])
    assert done.sum() >= ref_env.B
    if channel != "oracle":
        assert torch.stack([o["next", "episode", "deliveries"] for o in ref]).max() > 0
    if channel == "distributed":
        assert torch.stack([o["next", "episode", "collisions"] for o in ref]).max() > 0
    if edges:  # the pushing grids ran to the last slot: truncated, not finished
        truncated = torch.stack([o["next", "truncated"] for o in ref])
        assert truncated.sum() >= ref_env.B // 4


def test_backend_is_validated_before_any_work():
    with pytest.raises(ValueError, match="backend='nope'"):
        CPPOMDPEnv(num_envs=2, backend="nope")
    with pytest.raises(ValueError, match="device='cuda'"):
        CPPOMDPEnv(num_envs=2, backend="fused", device="cuda")


def test_auto_takes_the_fused_step_on_the_cpu():
    assert fused.resolve("auto", "cpu") == "fused"
    assert fused.resolve("auto", "cuda:0") == "torch"
    assert CPPOMDPEnv(num_envs=2).backend == "fused"


def test_a_new_scenario_runs_on_the_tensor_step(monkeypatch):
    """Extending the model: a scenario the C++ loops do not know falls back to 'torch' under 'auto'
    and is refused by 'fused', with a message that names the way out."""
    from cppomdp_rl.envs import cppomdp_env
    from cppomdp_rl.envs.scenarios import Muling

    class Drifting(Muling):
        pass

    monkeypatch.setitem(cppomdp_env.SCENARIOS, "muling", Drifting)
    assert CPPOMDPEnv(num_envs=2, task="muling").backend == "torch"
    with pytest.raises(ValueError, match="built-in scenarios"):
        CPPOMDPEnv(num_envs=2, task="muling", backend="fused")


def test_train_config_rejects_an_unknown_backend():
    from cppomdp_rl.config import TrainConfig, validate

    with pytest.raises(ValueError, match="env_backend='gpu'"):
        validate(TrainConfig(env_backend="gpu"))


@pytest.mark.parametrize("group,value", [("robot", 4), ("sensors", 9)])
def test_an_action_out_of_range_is_an_error_not_a_wild_read(group, value):
    # Checked in Python before the C++ step runs (tests/test_env_atomic_step.py: on both backends).
    env = CPPOMDPEnv(num_envs=3, task="debris", channel="centralized", backend="fused")
    td = env.reset().update(env.full_action_spec.zero())
    td[group, "action"][1] = value
    with pytest.raises(ValueError, match=rf"\('{group}', 'action'\)={value} is out of range"):
        env.step(td)


def test_the_build_is_keyed_by_the_source_and_its_checkout(tmp_path):
    """One build folder per checkout and source: a second checkout (another path, same bytes) and an
    edited step.cpp each get a name of their own, so neither rebuilds the other's; the same file
    keeps its name, so a later run loads the build without compiling."""
    source = tmp_path / "a" / "step.cpp"
    source.parent.mkdir()
    source.write_text("int f() { return 1; }")
    other = tmp_path / "b" / "step.cpp"
    other.parent.mkdir()
    other.write_text(source.read_text())
    assert fused.build_name(source) == fused.build_name(source)
    assert fused.build_name(source) != fused.build_name(other)
    name = fused.build_name(source)
    source.write_text("int f() { return 2; }")
    assert fused.build_name(source) != name
    assert fused.load().__name__ == fused.build_name(Path(fused.__file__).with_name("step.cpp"))
