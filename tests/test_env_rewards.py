"""Hand-built situations: the robot reward of SPEC.md (ρ, σ when χ holds, else 0), case by case.

Coordinates are 0-indexed (x = column, y = row, row 0 = bottom); with N = 12 the walls occupy rows
{1, 2}, {5, 6} and {9, 10}. Every situation is set up right after a reset (slot 0), so the step
is not a dynamics slot and the openings and targets stay where they are put.
"""

from __future__ import annotations

import pytest
import torch

from _helpers import TASKS, FREE, OBSTACLE, do_step, make_env, set_debris, set_muling

pytestmark = pytest.mark.usefixtures("step_backend")  # each test on the fused and on the tensor step

SIGMA, RHO = 0.3, 7.0
RIGHT, LEFT, UP, DOWN = 0, 1, 2, 3


def debris(pos, openings, vessel=(6, 11), channel="centralized"):
    env = make_env("debris", channel, B=1, seed=0, sigma=SIGMA, rho=RHO)
    td = env.reset()
    env.pos = torch.tensor([pos])
    env.vessel = torch.tensor([vessel])
    set_debris(env, [openings])
    return env, td


def reward(out):
    return float(out["next", "robot", "reward"])


def at(env, x, y):
    return int(env.map[0, y * env.cfg.N + x])


# ----------------------------------------------------------------------------- debris
@pytest.mark.parametrize("pos", [(4, 3), (4, 7), (11, 7), (0, 0)])
def test_debris_up_into_free_cell(pos):
    env, td = debris(pos, [pos[0], 0, 0])  # (0, 0) moves up into the first wall's opening
    out, _ = do_step(env, td, UP)
    assert reward(out) == pytest.approx(SIGMA)
    assert env.pos.tolist() == [[pos[0], pos[1] + 1]]


@pytest.mark.parametrize("pos,openings", [((4, 0), [7, 0, 0]), ((4, 4), [0, 9, 0]), ((2, 8), [0, 0, 11])])
def test_debris_up_into_wall_gives_nothing_and_stays(pos, openings):
    env, td = debris(pos, openings)
    assert at(env, pos[0], pos[1] + 1) == OBSTACLE
    out, _ = do_step(env, td, UP)
    assert reward(out) == 0.0
    assert env.pos.tolist() == [list(pos)]
    assert not out["next", "done"].any()


def test_debris_up_through_opening():
    env, td = debris((7, 0), [7, 0, 0])
    assert at(env, 7, 1) == FREE and at(env, 7, 2) == FREE and at(env, 6, 1) == OBSTACLE
    out, td = do_step(env, td, UP)
    assert reward(out) == pytest.approx(SIGMA) and env.pos.tolist() == [[7, 1]]
    out, td = do_step(env, td, UP)  # still in the opening, second wall row
    assert reward(out) == pytest.approx(SIGMA) and env.pos.tolist() == [[7, 2]]
    out, td = do_step(env, td, LEFT)  # inside the wall: into an obstacle
    assert reward(out) == 0.0 and env.pos.tolist() == [[7, 2]]


@pytest.mark.parametrize("pos,openings,toward,away", [
    ((4, 0), [8, 0, 0], RIGHT, LEFT),
    ((4, 0), [1, 0, 0], LEFT, RIGHT),
    ((6, 4), [0, 2, 0], LEFT, RIGHT),
    ((3, 8), [0, 0, 10], RIGHT, LEFT),
])
def test_debris_below_wall_sideways(pos, openings, toward, away):
    env, td = debris(pos, openings)
    out, _ = do_step(env, td, toward)
    assert reward(out) == pytest.approx(SIGMA)
    assert env.pos[0, 0] == pos[0] + (1 if toward == RIGHT else -1)
    env, td = debris(pos, openings)
    out, _ = do_step(env, td, away)
    assert reward(out) == 0.0
    env, td = debris(pos, openings)
    out, _ = do_step(env, td, DOWN)
    assert reward(out) == 0.0


def test_debris_sideways_without_wall_above_gives_nothing():
    # Row 3: the row above (4) is no wall; sideways moves earn nothing whatever the openings.
    for a in (LEFT, RIGHT):
        env, td = debris((5, 3), [0, 11, 0])
        out, _ = do_step(env, td, a)
        assert reward(out) == 0.0


def test_debris_at_edge_below_wall_off_map_gives_nothing():
    env, td = debris((0, 0), [5, 0, 0])
    out, _ = do_step(env, td, LEFT)  # off the map: stays, and |x - z| does not shrink
    assert reward(out) == 0.0 and env.pos.tolist() == [[0, 0]]


@pytest.mark.parametrize("x,toward,away", [(3, RIGHT, LEFT), (9, LEFT, RIGHT)])
def test_debris_top_row_toward_vessel(x, toward, away):
    env, td = debris((x, 11), [0, 0, 0], vessel=(6, 11))
    out, _ = do_step(env, td, toward)
    assert reward(out) == pytest.approx(SIGMA)
    env, td = debris((x, 11), [0, 0, 0], vessel=(6, 11))
    out, _ = do_step(env, td, away)
    assert reward(out) == 0.0
    env, td = debris((x, 11), [0, 0, 0], vessel=(6, 11))
    out, _ = do_step(env, td, UP)  # off the map
    assert reward(out) == 0.0 and env.pos.tolist() == [[x, 11]]


@pytest.mark.parametrize("channel", ["centralized", "distributed", "oracle"])
def test_debris_reaching_vessel(channel):
    env, td = debris((3, 11), [0, 0, 0], vessel=(6, 11), channel=channel)
    rewards = []
    for i in range(3):
        out, td = do_step(env, td, RIGHT)
        rewards.append(reward(out))
        assert bool(out["next", "terminated"]) == (i == 2)
        assert bool(out["next", "done"]) == (i == 2)
    assert rewards == pytest.approx([SIGMA, SIGMA, RHO])
    n = out["next"]
    assert n["episode", "n_step"].item() == 3
    assert n["episode", "success"].item() and not n["truncated"].item()
    assert n["episode", "return"].item() == pytest.approx(2 * SIGMA + RHO)


def test_debris_n_step_counts_slots_used():
    env, td = debris((6, 7), [0, 0, 6], vessel=(8, 11))
    moves = [LEFT, RIGHT, UP, UP, UP, UP, RIGHT, RIGHT]  # 8 slots: (6,7) → (6,11) → (8,11)
    for a in moves:
        out, td = do_step(env, td, a)
        if out["next", "done"].item():
            break
    assert env.pos.tolist() == [[8, 11]]
    assert out["next", "terminated"].item() and out["next", "episode", "n_step"].item() == len(moves)


# ----------------------------------------------------------------------------- muling
def muling(pos, targets, active, vessel=(5, 11), channel="centralized", n_targets=2, **kw):
    env = make_env("muling", channel, B=1, seed=0, sigma=SIGMA, rho=RHO, n_targets=n_targets, **kw)
    td = env.reset()
    env.pos = torch.tensor([pos])
    env.vessel = torch.tensor([vessel])
    set_muling(env, [targets], [active])
    return env, td


def test_muling_visiting_order_prefers_shorter_tour():
    # Robot (5,5), vessel (5,11); t_a = (5,7) is nearer (2) but close to the vessel, t_b = (5,0) is
    # farther (5). Tour via t_a first: 2 + 11 = 13; via t_b first: 5 + 4 = 9. So t_b comes first.
    for targets in ([(5, 7), (5, 0)], [(5, 0), (5, 7)]):  # both target indices
        env, td = muling((5, 5), targets, [True, True])
        out, _ = do_step(env, td, DOWN)
        assert reward(out) == pytest.approx(SIGMA), targets
        env, td = muling((5, 5), targets, [True, True])
        out, _ = do_step(env, td, UP)  # toward the nearer target, the longer tour
        assert reward(out) == 0.0, targets
        for a in (LEFT, RIGHT):
            env, td = muling((5, 5), targets, [True, True])
            out, _ = do_step(env, td, a)
            assert reward(out) == 0.0, (targets, a)


def test_muling_visiting_order_nearest_first_when_shorter():
    # t_a = (2,5) beside the robot, t_b = (5,10) by the vessel: t_a first (3 + 1 < 5 + 5.83).
    env, td = muling((5, 5), [(2, 5), (5, 10)], [True, True])
    out, _ = do_step(env, td, LEFT)
    assert reward(out) == pytest.approx(SIGMA)
    env, td = muling((5, 5), [(2, 5), (5, 10)], [True, True])
    out, _ = do_step(env, td, UP)  # toward t_b (and the vessel): not the shorter tour
    assert reward(out) == 0.0


def test_muling_one_target_left():
    # t0 active at (8,5); t1 visited, lying at (1,5): only t0 counts.
    for a, expect in ((RIGHT, SIGMA), (LEFT, 0.0), (UP, 0.0), (DOWN, 0.0)):
        env, td = muling((5, 5), [(8, 5), (1, 5)], [True, False])
        out, _ = do_step(env, td, a)
        assert reward(out) == pytest.approx(expect), a
    # the same with the indices swapped
    env, td = muling((5, 5), [(1, 5), (8, 5)], [False, True])
    out, _ = do_step(env, td, RIGHT)
    assert reward(out) == pytest.approx(SIGMA)


def test_muling_single_target_config():
    env, td = muling((5, 5), [(5, 2)], [True], n_targets=1)
    out, _ = do_step(env, td, DOWN)
    assert reward(out) == pytest.approx(SIGMA)
    env, td = muling((5, 5), [(5, 2)], [True], n_targets=1)
    out, _ = do_step(env, td, UP)
    assert reward(out) == 0.0


def test_muling_zero_targets_left_goes_for_vessel():
    for a, expect in ((UP, SIGMA), (DOWN, 0.0), (LEFT, 0.0), (RIGHT, 0.0)):
        env, td = muling((5, 5), [(5, 7), (5, 3)], [False, False])
        out, _ = do_step(env, td, a)
        assert reward(out) == pytest.approx(expect), a
    env, td = muling((5, 10), [(5, 7), (5, 3)], [False, False])
    out, _ = do_step(env, td, UP)
    assert reward(out) == pytest.approx(RHO)
    assert out["next", "terminated"].item() and out["next", "episode", "n_step"].item() == 1


def test_muling_vessel_with_a_target_left_is_not_success():
    # One active target far below: stepping onto the vessel moves away from it, reward 0, no end.
    env, td = muling((5, 10), [(5, 0), (0, 0)], [True, False])
    out, td = do_step(env, td, UP)
    assert env.pos.tolist() == [[5, 11]]
    assert reward(out) == 0.0 and not out["next", "done"].item()
    # Moving onto the vessel while also moving toward the remaining target: σ, not ρ.
    env, td = muling((4, 11), [(9, 11), (0, 0)], [True, False])
    out, td = do_step(env, td, RIGHT)
    assert env.pos.tolist() == [[5, 11]]
    assert reward(out) == pytest.approx(SIGMA) and not out["next", "done"].item()


def test_muling_visit_then_vessel():
    env, td = muling((5, 8), [(5, 9), (2, 2)], [True, False])
    out, td = do_step(env, td, UP)  # onto the last target
    assert reward(out) == pytest.approx(SIGMA)
    assert env.scenario.active.tolist() == [[False, False]]
    assert env.map[0, 9 * 12 + 5] == FREE  # visited targets leave the map
    out, td = do_step(env, td, UP)
    out, td = do_step(env, td, UP)
    assert reward(out) == pytest.approx(RHO) and out["next", "terminated"].item()
    assert out["next", "episode", "n_step"].item() == 3
    assert out["next", "episode", "return"].item() == pytest.approx(2 * SIGMA + RHO)


def test_muling_last_target_on_the_vessel():
    # Visiting the last target on the vessel's cell completes the mission in the same slot.
    env, td = muling((5, 10), [(5, 11), (0, 0)], [True, False])
    out, _ = do_step(env, td, UP)
    assert reward(out) == pytest.approx(RHO) and out["next", "terminated"].item()


def test_muling_both_targets_in_order():
    env, td = muling((5, 1), [(5, 3), (5, 6)], [True, True], vessel=(5, 11))
    rewards = []
    for _ in range(10):
        out, td = do_step(env, td, UP)
        rewards.append(reward(out))
        if out["next", "done"].item():
            break
    # the targets are visited by moves 2 and 5, before the first drift (after move 5) can move them
    assert rewards == pytest.approx([SIGMA] * 9 + [RHO])
    assert out["next", "episode", "n_step"].item() == 10


def test_sigma_progress_schedule():
    """sigma_schedule='progress' (off by default): σ grows with the mission's stage."""
    env = make_env("debris", "centralized", B=1, seed=0, sigma=SIGMA, rho=RHO, sigma_schedule="progress")
    td = env.reset()
    env.pos = torch.tensor([[4, 3]])
    set_debris(env, [[0, 0, 0]])
    out, _ = do_step(env, td, UP)  # lands on row 4 of 0..11
    assert reward(out) == pytest.approx(SIGMA * (1 + 4 / 11))
    env, td = muling((5, 5), [(5, 7), (1, 1)], [True, False], sigma_schedule="progress")
    out, _ = do_step(env, td, UP)
    assert reward(out) == pytest.approx(SIGMA * 1.5)  # one of two targets visited


@pytest.mark.parametrize("task", TASKS)
def test_retreat_penalty_makes_back_and_forth_worthless(task):
    """SPEC's σ pays a step toward the goal and the step back nothing: oscillating earns σ/2 per
    slot. retreat_penalty (off by default) charges −σ for the way back, so the pair nets 0."""
    for penalty, expected in ((False, [SIGMA, 0.0]), (True, [SIGMA, -SIGMA])):
        if task == "debris":  # below the first wall's opening at x=7: right is toward it
            env, td = debris((5, 0), [7, 0, 0])
            env.cfg.retreat_penalty = penalty
            moves = [RIGHT, LEFT]
        else:  # one target left at (9, 5): right is toward it
            env, td = muling((5, 5), [(9, 5), (1, 1)], [True, False], retreat_penalty=penalty)
            moves = [RIGHT, LEFT]
        got = []
        for a in moves:
            out, td = do_step(env, td, a)
            got.append(reward(out))
        assert got == pytest.approx(expected), (task, penalty)
        assert env.pos.tolist() == [[5, 0] if task == "debris" else [5, 5]]


@pytest.mark.parametrize("chi_move,paid", [("attempted", SIGMA), ("executed", 0.0)])
def test_chi_move_decides_whether_a_blocked_push_toward_an_opening_pays(chi_move, paid):
    """The robot stands in the first wall's lower row (its cell stays free after the opening
    drifted from 7 to 9) and pushes right, toward the opening, into a wall cell: it stays. The
    paper's χ judges the attempted move and pays σ; env.chi_move=executed pays nothing."""
    env, td = debris((7, 1), [9, 0, 0])
    env.cfg.chi_move = chi_move
    assert at(env, 8, 1) == OBSTACLE
    out, td = do_step(env, td, RIGHT)
    assert env.pos.tolist() == [[7, 1]] and reward(out) == pytest.approx(paid)
    env.pos = torch.tensor([[7, 0]])  # below the wall: the same push toward the opening moves, σ either way
    out, _ = do_step(env, td, RIGHT)
    assert env.pos.tolist() == [[8, 0]] and reward(out) == pytest.approx(SIGMA)


def test_retreat_penalty_does_not_charge_a_blocked_move():
    env, td = debris((4, 0), [7, 0, 0])
    env.cfg.retreat_penalty = True
    out, _ = do_step(env, td, UP)  # into the wall: stays, no σ, and no penalty
    assert reward(out) == 0.0 and env.pos.tolist() == [[4, 0]]


@pytest.mark.parametrize("flag", [False, True])
def test_targets_left_in_obs_marks_the_vessel_with_the_count(flag):
    """env.targets_left_in_obs: the vessel's cell reads 1 + targets left (2 → 1 → 0 visits);
    off (SPEC), it is a plain one-hot throughout."""
    env, td = muling((5, 8), [(5, 9), (5, 10)], [True, True], targets_left_in_obs=flag)
    vessel_channel = lambda t: t["robot", "observation"][0, 3]  # noqa: E731
    seen = []
    for _ in range(2):
        out, td = do_step(env, td, UP)
        v = vessel_channel(out["next"])
        assert (v != 0).sum() == 1 and v[11, 5] > 0  # only the vessel's cell, (x=5, y=11)
        seen.append(int(v[11, 5]))
    assert seen == ([2, 1] if flag else [1, 1])
    assert reward(out) == pytest.approx(SIGMA) and not out["next", "done"].item()
