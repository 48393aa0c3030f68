"""Property tests: random seeds, configs and action sequences, every slot checked against SPEC.md.

Each example runs a batch of grids for a few dozen slots through `env.step` + `step_mdp`, with the
partial resets of `step_and_maybe_reset` done by hand (so that the state between the step and the
reset can be inspected). A reference written from SPEC.md and the env docstring, independent of the
env's tables, predicts every slot: the move, the map, belief and AoI, deliveries, χ and the rewards.
"""

from __future__ import annotations

import math

import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from torchrl.envs.utils import step_mdp

from _helpers import (FREE, MOVES, OBSTACLE, TARGET, TASK_CHANNELS, UNKNOWN, block_cells_ref, dist,
                      fov_ref, make_env, snapshot, wall_rows)

# The step backend is a function-scoped fixture, the same for every example of one test run.
SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
pytestmark = pytest.mark.usefixtures("step_backend")  # each test on the fused and on the tensor step
B, STEPS = 4, 36
UP = 2


# ----------------------------------------------------------------------------- strategies
@st.composite
def runs(draw, tasks=("debris", "muling"), channels=("centralized", "distributed", "oracle")):
    task, channel = draw(st.sampled_from([tc for tc in TASK_CHANNELS if tc[0] in tasks and tc[1] in channels]))
    cfg = dict(
        K=draw(st.sampled_from([100, 14])),  # 14: episodes truncate and auto-reset within the run
        K_p=draw(st.sampled_from([5, 3])),
        v_l=draw(st.sampled_from([1.0, 1.5, 2.0])),
        aoi_cap=draw(st.sampled_from([0, 6])),
        eta=draw(st.sampled_from([1.0, 0.5])),
        sigma=draw(st.sampled_from([0.22, 0.5])),
        rho=draw(st.sampled_from([10.0, 3.0])),
    )
    seed = draw(st.integers(0, 2**31 - 1))
    # 0..5, with 4 and 5 meaning "up": half the moves go up, so robots meet walls and the top row.
    robot = draw(st.lists(st.integers(0, 5), min_size=STEPS * B, max_size=STEPS * B))
    robot = [UP if a >= 4 else a for a in robot]
    if channel == "distributed":
        # a bitmask of transmitting buoys per grid and slot: silence, one buoy, or any subset
        one = st.sampled_from([1 << g for g in range(9)])
        sensors = draw(st.lists(st.one_of(st.just(0), one, st.integers(0, 511)), min_size=STEPS * B, max_size=STEPS * B))
        sensors = [[(m >> g) & 1 for g in range(9)] for m in sensors]
    elif channel == "centralized":
        sensors = [[s] for s in draw(st.lists(st.integers(0, 8), min_size=STEPS * B, max_size=STEPS * B))]
    else:
        sensors = [[0]] * (STEPS * B)
    return task, channel, cfg, seed, torch.tensor(robot).view(STEPS, B), torch.tensor(sensors).view(STEPS, B, -1)


# ----------------------------------------------------------------------------- reference
def cell(p, N):
    return int(p[1]) * N + int(p[0])


def inside(p, N):
    return 0 <= p[0] < N and 0 <= p[1] < N


def debris_map_ref(openings, robot, N):
    m = torch.full((N, N), FREE, dtype=torch.uint8)
    for j, rows in enumerate(wall_rows(N)):
        for y in rows:
            m[y] = OBSTACLE
            m[y, int(openings[j])] = FREE
    m[int(robot[1]), int(robot[0])] = FREE  # robot_cell_stays_free (default)
    return m.flatten()


def muling_map_ref(targets, active, N):
    m = torch.full((N * N,), FREE, dtype=torch.uint8)
    for t, a in zip(targets, active):
        if a:
            m[cell(t, N)] = TARGET
    return m


def chi_ref(env, S, b, a):
    """χ of SPEC / the paper's Appendix from the state at k (snapshot S) and the move a.

    Returns None where float round-off could decide (a near-tie in the tour comparison).
    """
    N = env.cfg.N
    x = S["pos"][b].tolist()
    att = [x[0] + MOVES[a][0], x[1] + MOVES[a][1]]
    xv = S["vessel"][b].tolist()
    if env.cfg.task == "debris":
        up_free = a == UP and inside(att, N) and int(S["map"][b, cell(att, N)]) == FREE
        gap = False
        for j, rows in enumerate(wall_rows(N)):
            if x[1] + 1 in rows:
                z = int(S["openings"][b, j])
                gap = gap or abs(att[0] - z) < abs(x[0] - z)
        top = x[1] == N - 1 and dist(att, xv) < dist(x, xv)
        return up_free or gap or top
    t = S["targets"][b].tolist()
    act = S["active"][b].tolist()
    closer = lambda g: dist(att, g) < dist(x, g)  # noqa: E731
    n = sum(act)
    if n == 2:
        out = False
        for i in (0, 1):
            j = 1 - i
            lhs, rhs = dist(x, t[i]) + dist(t[j], xv), dist(x, t[j]) + dist(t[i], xv)
            if closer(t[i]) and abs(lhs - rhs) < 1e-4 and t[i] != t[j]:
                return None
            out = out or (closer(t[i]) and lhs < rhs)
        return out
    if n == 1:
        return closer(t[act.index(True)])
    return closer(xv)


class Checker:
    """Predicts each slot from the previous one and checks the env; tracks sensor windows."""

    def __init__(self, env):
        self.env, self.cfg = env, env.cfg
        self.N = env.cfg.N
        B, G = env.B, env.G
        self.win_robot = torch.zeros(B)  # robot reward summed over the open window
        self.win_sensor = torch.zeros(B, G)
        self.win_coll = torch.zeros(B, G, dtype=torch.bool)
        self.win_open = torch.zeros(B, dtype=torch.bool)
        self.n_windows = 0

    def close_window(self, b):
        if self.win_open[b]:
            expect = torch.where(self.win_coll[b], -self.cfg.eta, self.win_robot[b])
            assert torch.allclose(self.win_sensor[b], expect, atol=1e-5), (b, self.win_sensor[b], expect)
            self.n_windows += 1
        self.win_open[b] = False

    def step(self, S, P, robot, sensors, nxt):
        env, cfg, N = self.env, self.cfg, self.N
        r = nxt["robot", "reward"][:, 0]
        rs = nxt["sensors", "reward"][:, :, 0]
        for b in range(env.B):
            live = not bool(S["terminated"][b] | S["truncated"][b])
            a = int(robot[b])
            pos, new = S["pos"][b].tolist(), P["pos"][b].tolist()

            # --- the robot is on the map, never on an obstacle, and moves by SPEC's rule
            assert inside(new, N) and int(P["map"][b, cell(new, N)]) != OBSTACLE
            att = [pos[0] + MOVES[a][0], pos[1] + MOVES[a][1]]
            ok = live and inside(att, N) and int(S["map"][b, cell(att, N)]) != OBSTACLE
            assert new == (att if ok else pos), (b, pos, a, new)
            assert P["vessel"][b].tolist() == S["vessel"][b].tolist()
            assert int(P["k"][b]) == int(S["k"][b]) + live

            # --- rewards, success and done flags
            success = False
            if live and new == S["vessel"][b].tolist():
                if cfg.task == "debris":
                    success = True
                else:  # every target visited, counting one visited by this very move
                    success = all((not act) or t == new for t, act in zip(S["targets"][b].tolist(), S["active"][b].tolist()))
            chi = chi_ref(env, S, b, a) if live else False
            rv = float(r[b])
            assert any(math.isclose(rv, v, abs_tol=1e-6) for v in (0.0, cfg.sigma, cfg.rho)), rv
            if success:
                assert math.isclose(rv, cfg.rho, rel_tol=1e-6)
            elif chi is not None:
                assert math.isclose(rv, cfg.sigma if chi else 0.0, abs_tol=1e-6), (b, S["pos"][b], a, chi, rv)
            assert bool(P["terminated"][b]) == (bool(S["terminated"][b]) or success)
            assert bool(P["truncated"][b]) == (bool(S["truncated"][b]) or (live and not success and int(P["k"][b]) >= cfg.K))
            assert math.isclose(float(P["ep_return"][b]), float(S["ep_return"][b]) + rv, abs_tol=1e-4)

            # --- map dynamics only at slots k+1 ≡ 0 (mod K_p); the true map follows the scenario state
            dyn = live and not success and (int(S["k"][b]) + 1) % cfg.K_p == 0
            if cfg.task == "debris":
                if not dyn:
                    assert (P["openings"][b] == S["openings"][b]).all()
                assert ((P["openings"][b] >= 0) & (P["openings"][b] < N)).all()
                assert (P["map"][b] == debris_map_ref(P["openings"][b], P["pos"][b], N)).all()
            else:
                if not dyn:
                    assert (P["targets"][b] == S["targets"][b]).all()
                # visited targets stay where they were visited, and never come back
                gone = ~S["active"][b]
                assert (P["targets"][b][gone] == S["targets"][b][gone]).all()
                assert not (P["active"][b] & gone).any()
                for i in range(cfg.n_targets):
                    on_robot = P["targets"][b, i].tolist() == new
                    if bool(S["active"][b, i]) and not bool(P["active"][b, i]):
                        assert on_robot, (b, i)  # visited only where robot and target share a cell
                    if live and bool(P["active"][b, i]):
                        assert not on_robot, (b, i)  # ... and always when they do
                assert (P["map"][b] == muling_map_ref(P["targets"][b], P["active"][b], N)).all()

            # --- the channel: which cells reach the robot
            comm = live and int(S["k"][b]) % cfg.K_p == 0
            delivered = torch.zeros(N * N, dtype=torch.bool)
            tx = sensors[b] == 1
            n_tx = int(tx.sum()) if comm and cfg.channel == "distributed" else 0
            if comm and cfg.channel == "centralized":
                delivered = block_cells_ref(int(sensors[b, 0]), N)
            if comm and cfg.channel == "distributed" and n_tx == 1:
                delivered = block_cells_ref(int(tx.long().argmax()), N)
            d_deliv = int(P["ep_deliv"][b] - S["ep_deliv"][b])
            d_tx = int(P["ep_tx"][b] - S["ep_tx"][b])
            d_coll = int(P["ep_coll"][b] - S["ep_coll"][b])
            if cfg.channel == "centralized":
                assert (d_deliv, d_tx, d_coll) == (int(comm), int(comm), 0)
            elif cfg.channel == "distributed":
                assert (d_deliv, d_tx, d_coll) == (int(n_tx == 1), n_tx, int(n_tx >= 2))
            else:
                assert (d_deliv, d_tx, d_coll) == (0, 0, 0)

            # --- belief and AoI
            if not live:  # frozen
                assert (P["belief"][b] == S["belief"][b]).all() and (P["aoi"][b] == S["aoi"][b]).all()
            elif cfg.channel == "oracle":
                assert (P["belief"][b] == P["map"][b]).all() and (P["aoi"][b] == 0).all()
            else:
                fresh = fov_ref(new[0], new[1], N, cfg.v_l) | delivered
                assert (P["belief"][b][fresh] == P["map"][b][fresh]).all()
                assert (P["aoi"][b][fresh] == 0).all()
                assert (P["belief"][b][~fresh] == S["belief"][b][~fresh]).all()
                aged = (S["aoi"][b][~fresh].long() + 1).clamp(max=cfg.aoi_max)
                assert (P["aoi"][b][~fresh].long() == aged).all()  # >= 1: AoI is 0 exactly on `fresh`

            # --- sensor reward shares
            if cfg.channel != "distributed":
                assert torch.allclose(rs[b], r[b].expand_as(rs[b]))
                continue
            if comm:
                self.close_window(b)
                self.win_open[b] = True
                self.win_robot[b], self.win_sensor[b] = 0.0, 0.0
                self.win_coll[b] = tx & (n_tx >= 2)
                expect = torch.where(self.win_coll[b], -cfg.eta, rv)
            else:
                expect = torch.where(self.win_coll[b] | (not live), 0.0, rv if live else 0.0)
            assert torch.allclose(rs[b], expect, atol=1e-6), (b, comm, rs[b], expect)
            if live:
                self.win_robot[b] += rv
                self.win_sensor[b] += rs[b]
            if bool(P["terminated"][b] | P["truncated"][b]):
                self.close_window(b)

    def reset_rows(self, P, R, mask):
        """Rows in `mask` were reset (fresh episode); the others are untouched."""
        env, cfg, N = self.env, self.cfg, self.N
        for b in range(env.B):
            if not mask[b]:
                for key in P:
                    assert (R[key][b] == P[key][b]).all(), key
                continue
            x = R["pos"][b].tolist()
            assert x[1] == 0 and 0 <= x[0] < N and R["vessel"][b, 1] == N - 1
            assert int(R["k"][b]) == 0 and not R["terminated"][b] and not R["truncated"][b]
            for key in ("ep_return", "ep_tx", "ep_coll", "ep_deliv"):
                assert float(R[key][b]) == 0, key
            if cfg.channel == "oracle":
                assert (R["belief"][b] == R["map"][b]).all() and (R["aoi"][b] == 0).all()
            else:
                f = fov_ref(x[0], x[1], N, cfg.v_l)
                assert (R["belief"][b][f] == R["map"][b][f]).all() and (R["aoi"][b][f] == 0).all()
                assert (R["belief"][b][~f] == UNKNOWN).all() and (R["aoi"][b][~f] == cfg.aoi_max).all()
            if cfg.task == "muling":
                for i in range(cfg.n_targets):
                    assert bool(R["active"][b, i]) == (R["targets"][b, i].tolist() != x)


def run(task, channel, cfg, seed, robot, sensors, checker_cls=Checker):
    env = make_env(task, channel, B=B, seed=seed, **cfg)
    td = env.reset()
    chk = checker_cls(env)
    S = snapshot(env)
    chk.reset_rows(S, S, torch.ones(B, dtype=torch.bool))
    for t in range(STEPS):
        td.set(("robot", "action"), robot[t].clone())
        td.set(("sensors", "action"), sensors[t].clone())
        out = env.step(td)
        P = snapshot(env)
        chk.step(S, P, robot[t], sensors[t], out["next"])
        # the observation is the state
        obs = out["next", "robot", "observation"].flatten(-2)
        assert (obs[:, 0] == P["belief"]).all() and (obs[:, 1] == P["aoi"]).all()
        assert (out["next", "slot"][:, 0] == P["k"]).all()
        td = step_mdp(out)
        done = td["done"].clone()
        if done.any():  # what step_and_maybe_reset does
            td.set("_reset", done)
            td = env.reset(td)
            R = snapshot(env)
            chk.reset_rows(P, R, done[:, 0])
            P = R
        S = P
    return env, chk


# ----------------------------------------------------------------------------- tests
@SETTINGS
@given(runs(tasks=("debris",)))
def test_debris_slots_follow_spec(r):
    run(*r)


@SETTINGS
@given(runs(tasks=("muling",)))
def test_muling_slots_follow_spec(r):
    run(*r)


@SETTINGS
@given(runs(channels=("distributed",)))
def test_distributed_sensor_windows(r):
    """Collision windows: colliders get -η at the comm slot and 0 after; window sums match SPEC."""
    _, chk = run(*r)
    assert chk.n_windows >= STEPS // 5 * B - B  # windows were actually checked


def test_openings_and_targets_drift():
    """The 'only at dynamics slots' property is not vacuous: the moving parts do move there."""
    for task in ("debris", "muling"):
        env = make_env(task, "centralized", B=32, seed=5)
        td = env.reset()
        changed_at = set()
        for k in range(12):
            before = snapshot(env)
            td.set(("robot", "action"), torch.full((32,), 1))
            td.set(("sensors", "action"), torch.zeros(32, 1, dtype=torch.long))
            td = step_mdp(env.step(td))
            key = "openings" if task == "debris" else "targets"
            if not (getattr(env.scenario, key) == before[key]).all():
                changed_at.add(k + 1)
        assert changed_at == {5, 10}, (task, changed_at)


def test_drift_distribution_matches_spec():
    """P(z' = z) ∝ (N - |z - z_prev|)² for openings and for each target coordinate (SPEC.md)."""
    B, N = 6000, 12
    z = torch.arange(N, dtype=torch.float64)
    for task in ("debris", "muling"):
        env = make_env(task, "centralized", B=B, seed=9)
        td = env.reset()
        if task == "debris":
            env.scenario._set(torch.arange(B), torch.tensor([[2, 6, 11]]).expand(B, 3))
        else:
            env.scenario.targets = torch.tensor([[[2, 6], [11, 0]]]).expand(B, 2, 2).clone()
            env.scenario.active = torch.ones(B, 2, dtype=torch.bool)
            env.pos = torch.tensor([[0, 11]]).expand(B, 2).clone()  # away from every target path
        env.map = env.scenario.true_map(env.grid.cell_id(env.pos))
        for _ in range(env.cfg.K_p):  # the K_p-th step is a dynamics slot
            td.set(("robot", "action"), torch.full((B,), 2))  # up: from row 0 or the top row
            td.set(("sensors", "action"), torch.zeros(B, 1, dtype=torch.long))
            td = step_mdp(env.step(td))
        if task == "debris":
            samples = {prev: env.scenario.openings[:, j] for j, prev in enumerate((2, 6, 11))}
        else:
            t = env.scenario.targets
            samples = {2: t[:, 0, 0], 6: t[:, 0, 1], 11: t[:, 1, 0], 0: t[:, 1, 1]}
        for prev, got in samples.items():
            w = (N - (z - prev).abs()) ** 2
            expect = w / w.sum()
            freq = torch.bincount(got, minlength=N).double() / B
            assert (freq - expect).abs().max() < 0.02, (task, prev, freq, expect)
