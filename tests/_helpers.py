"""Shared helpers for the simulator tests.

The helpers re-derive the geometry (blocks, field of view, walls) from SPEC.md instead of reading
the env's precomputed tables, so that a test compares the env against an independent reference.
"""

from __future__ import annotations

import math

import torch
from tensordict import TensorDict
from torchrl.envs.utils import step_mdp

from cppomdp_rl import CPPOMDPEnv
from cppomdp_rl.envs.channels import CHANNELS as _CHANNELS
from cppomdp_rl.envs.grid import FREE, MOVES, OBSTACLE, TARGET, UNKNOWN
from cppomdp_rl.envs.scenarios import SCENARIOS

TASKS = tuple(SCENARIOS)  # the registries' names, in their order
CHANNELS = tuple(_CHANNELS)

STATE_ATTRS = ("pos", "vessel", "k", "map", "belief", "aoi", "terminated", "truncated",
               "window_collided", "ep_return", "ep_tx", "ep_coll", "ep_deliv")

__all__ = ["TASKS", "CHANNELS", "STATE_ATTRS", "FREE", "MOVES", "OBSTACLE", "TARGET", "UNKNOWN",
           "make_env", "snapshot", "scenario_state", "wall_rows", "block_of", "block_cells_ref",
           "fov_ref", "do_step", "set_debris", "set_muling", "refresh_map", "rand_actions", "dist",
           "TASK_CHANNELS"]


# The step backend `make_env` builds when a test names none: "auto" (the fused step where it runs),
# or the one the `step_backend` fixture (tests/conftest.py) sets for each run of a test.
DEFAULT_BACKEND = "auto"


def make_env(task="debris", channel="centralized", B=4, seed=0, **kw) -> CPPOMDPEnv:
    kw.setdefault("backend", DEFAULT_BACKEND)
    return CPPOMDPEnv(task=task, channel=channel, num_envs=B, seed=seed, **kw)


def scenario_state(env) -> dict[str, torch.Tensor]:
    if env.cfg.task == "debris":
        return {"openings": env.scenario.openings.clone(), "walls": env.scenario.walls.clone()}
    return {"targets": env.scenario.targets.clone(), "active": env.scenario.active.clone()}


def snapshot(env) -> dict[str, torch.Tensor]:
    """Deep copy of every piece of env state (scenario state is updated in place, so clone)."""
    s = {a: getattr(env, a).clone() for a in STATE_ATTRS}
    s.update(scenario_state(env))
    return s


def wall_rows(N: int) -> list[tuple[int, int]]:
    """SPEC's 1-indexed wall rows {2,3}, {N/2, N/2+1}, {N-2, N-1}, 0-indexed."""
    return [(1, 2), (N // 2 - 1, N // 2), (N - 3, N - 2)]


def block_of(x: int, y: int, N: int, per_side: int = 3) -> int:
    b = N // per_side
    return (y // b) * per_side + x // b


def block_cells_ref(block: int, N: int, per_side: int = 3) -> torch.Tensor:
    """[N*N] bool mask of the cells of `block` (blocks row-major from the bottom-left)."""
    b = N // per_side
    bx, by = block % per_side, block // per_side
    m = torch.zeros(N, N, dtype=torch.bool)  # [y, x]
    m[by * b:(by + 1) * b, bx * b:(bx + 1) * b] = True
    return m.flatten()


def fov_ref(x: int, y: int, N: int, v_l: float) -> torch.Tensor:
    """[N*N] bool mask of the cells within Euclidean distance v_l of (x, y)."""
    ys, xs = torch.meshgrid(torch.arange(N), torch.arange(N), indexing="ij")
    d = ((xs - x) ** 2 + (ys - y) ** 2).float().sqrt()
    return (d <= v_l + 1e-9).flatten()


def rand_actions(env, gen: torch.Generator) -> TensorDict:
    B, G, n = env.B, env.G, env.cfg.sensor_actions
    return TensorDict(
        {"robot": TensorDict({"action": torch.randint(4, (B,), generator=gen)}, batch_size=[B]),
         "sensors": TensorDict({"action": torch.randint(n, (B, G), generator=gen)}, batch_size=[B, G])},
        batch_size=[B],
    )


def do_step(env, td, robot, sensors=None):
    """One env.step with the given actions; returns (stepped td with "next", the next root td)."""
    B, G = env.B, env.G
    robot = torch.as_tensor(robot, dtype=torch.long).reshape(-1).expand(B).clone()
    if sensors is None:
        sensors = torch.zeros(B, G, dtype=torch.long)
    sensors = torch.as_tensor(sensors, dtype=torch.long).reshape(B, G)
    td = td.clone()
    td.set(("robot", "action"), robot)
    td.set(("sensors", "action"), sensors)
    out = env.step(td)
    return out, step_mdp(out)


def refresh_map(env):
    """Recomputes the true map from the scenario state (after the scenario state was edited)."""
    env.map = env.scenario.true_map(env.grid.cell_id(env.pos))


def set_debris(env, openings):
    """Sets the openings z_j [B, 3] (column indices) and rebuilds the walls and the map."""
    openings = torch.as_tensor(openings, dtype=torch.long).reshape(env.B, 3)
    env.scenario._set(torch.arange(env.B), openings)
    refresh_map(env)


def set_muling(env, targets, active):
    env.scenario.targets = torch.as_tensor(targets, dtype=torch.long).reshape(env.B, -1, 2).clone()
    env.scenario.active = torch.as_tensor(active, dtype=torch.bool).reshape(env.B, -1).clone()
    refresh_map(env)


def dist(a, b) -> float:
    return math.dist(tuple(a), tuple(b))


TASK_CHANNELS = [(t, c) for t in TASKS for c in CHANNELS]


def experiment_script(name: str, module: str | None = None):
    """experiments/<name>.py imported as a module: the scripts are files to run, not a package."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "experiments" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(module or name, path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    return script
