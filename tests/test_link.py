"""The link under the channel (envs/channels/link.py): erasure and Gilbert-Elliott loss, delay."""

from __future__ import annotations

import math

import pytest
import torch
from _helpers import do_step, make_env, set_debris

from cppomdp_rl.envs.channels.link import Link, LinkConfig, receive_late

ERASURE = {"model": "erasure", "p": 0.2}
GE = {"model": "gilbert_elliott", "p_gb": 0.1, "p_bg": 0.4, "loss_good": 0.0, "loss_bad": 1.0}


def rollout(env, steps: int, seed: int = 0):
    """Random robot moves, the sensor sends a random block (every slot a delivery where K_p = 1);
    the observations of every step and the link counters of the finished episodes."""
    g = torch.Generator().manual_seed(seed)
    td, obs, ends = env.reset(), [], []
    for _ in range(steps):
        td["robot", "action"] = torch.randint(4, (env.B,), generator=g)
        td["sensors", "action"] = torch.randint(env.cfg.sensor_actions, (env.B, env.G), generator=g)
        out, td = env.step_and_maybe_reset(td)
        obs.append(out["next", "robot", "observation"].clone())
        done = out["next", "done"].squeeze(-1)
        if done.any():
            ends.append(out["next", "episode"][done].clone())
    return obs, torch.cat(ends) if ends else None


@pytest.mark.parametrize("p", [0.2, 0.5])
def test_erasure_loses_a_share_p_of_the_deliveries(p):
    env = make_env("debris", "centralized", B=256, K_p=1, link={"model": "erasure", "p": p}, backend="torch")
    _, ends = rollout(env, 400)
    sent, lost = int(ends["deliveries"].sum()), int(ends["lost"].sum())
    se = math.sqrt(p * (1 - p) / sent)
    assert sent > 20_000
    assert abs(lost / sent - p) < 3 * se, (lost / sent, p, se)


def test_gilbert_elliott_stationary_loss_and_mean_burst_match_their_closed_forms():
    cfg = LinkConfig(**GE)
    B, T = 512, 4000
    link, rng = Link(cfg, B, 16, "cpu"), torch.Generator().manual_seed(3)
    link.reset(torch.arange(B), rng)
    cells, comm = torch.zeros(B, 16, dtype=torch.long), torch.ones(B, dtype=torch.bool)
    lost = torch.stack([link.transmit(cells, comm, torch.zeros(B, 144, dtype=torch.uint8), rng)[3]
                        for _ in range(T)], 1)  # [B, T]
    assert cfg.mean_loss == pytest.approx(0.2) and cfg.stationary_bad == pytest.approx(0.2)
    rate = lost.float().mean().item()
    assert abs(rate - cfg.mean_loss) < 0.01, rate  # ~2M correlated draws: sd ~0.0006
    # Bursts: maximal runs of lost deliveries (loss_bad = 1, loss_good = 0: the bad state's sojourns).
    starts = (lost[:, 1:] & ~lost[:, :-1]).sum().item()
    runs_ = starts + lost[:, 0].sum().item()
    assert abs(lost.sum().item() / runs_ - 1 / cfg.p_bg) < 0.05 * (1 / cfg.p_bg), lost.sum().item() / runs_


def test_gilbert_elliott_in_the_env_loses_its_mean_loss():
    env = make_env("muling", "centralized", B=256, K_p=1, link=GE, backend="torch")
    _, ends = rollout(env, 400)
    rate = ends["lost"].sum().item() / ends["deliveries"].sum().item()
    assert abs(rate - 0.2) < 0.02, rate


@pytest.mark.parametrize("link", [{"model": "ideal", "delay": 0}, {"model": "erasure", "p": 0.0},
                                  {"model": "gilbert_elliott", "p_gb": 0.3, "p_bg": 0.3, "loss_bad": 0.0}])
@pytest.mark.parametrize("channel", ["centralized", "distributed"])
def test_a_link_that_loses_nothing_gives_todays_trajectories(link, channel):
    """The link draws from its own generator: with nothing lost and no delay, the same observations
    as the paper's link, bit for bit (and the paper's link is today's fused step)."""
    ref, _ = rollout(make_env("debris", channel, B=16, K_p=2, backend="fused"), 150)
    got, _ = rollout(make_env("debris", channel, B=16, K_p=2, link=link, backend="torch"), 150)
    assert all(torch.equal(a, b) for a, b in zip(ref, got))


def test_lost_blocks_deliver_nothing_and_the_aoi_keeps_growing():
    env = make_env("debris", "centralized", B=4, K_p=1, link={"model": "erasure", "p": 1.0}, backend="torch")
    td = env.reset()
    for _ in range(6):
        _, td = do_step(env, td, robot=[2], sensors=torch.full((4, 1), 8))  # block 8: top right, far from the start row
    aoi = td["robot", "observation"][:, 1].flatten(1)
    block8 = env.grid.block_cells[8]
    assert (aoi[:, block8] == env.cfg.aoi_max).all()  # never seen, never delivered
    assert (td["episode", "lost"].squeeze(-1) == 6).all() and (td["episode", "deliveries"].squeeze(-1) == 6).all()


def test_a_delayed_block_shows_the_map_it_was_sent_with_aoi_d_on_arrival():
    """Hand-built debris grid, delay d = 2: the block sent at slot 0 (the map of slot 1, openings in
    the centre block) arrives at slot 3, after the walls moved, showing the map of slot 1 with AoI 2."""
    d = 2
    env = make_env("debris", "centralized", B=1, K_p=2, link={"model": "ideal", "delay": d}, backend="torch")
    td = env.reset()
    set_debris(env, [[5, 5, 5]])  # openings inside the centre block
    block = 4  # the centre block: rows 4-7, crossed by the middle wall (rows 5-6)
    cells = env.grid.block_cells[block]
    maps = []
    for k in range(4):
        _, td = do_step(env, td, robot=[2] if k == 0 else [3], sensors=[[block if k == 0 else 0]])
        maps.append(env.map[0, cells].clone())  # the true map of slot k+1
        if k == 0:  # the walls move by hand once the block is sent: openings out of the centre block
            set_debris(env, [[10, 10, 10]])
        obs = td["robot", "observation"][0].flatten(1)
        if k < d:  # slots 1 and 2: in flight
            assert (obs[1, cells] == env.cfg.aoi_max).all()
    fov = set(env.grid.fov_cells[env.grid.cell_id(env.pos)][0].tolist())
    unseen = torch.tensor([c not in fov for c in cells.tolist()])
    belief, aoi = obs[0, cells], obs[1, cells]
    # Arrived at slot 3 (delivered by the slot-2 step's ring, shown after slot 3's step): AoI d + 1
    # one slot later, the content of slot 1's map where the robot has not looked since.
    assert (aoi[unseen] == d + 1).all()
    assert torch.equal(belief[unseen], maps[0][unseen])
    assert not torch.equal(maps[0], env.map[0, cells]), "the walls must have moved in between"
    assert td["episode", "delayed"].item() == 2  # sent at slots 0 and 2 (that one still in flight)


def test_a_delayed_block_does_not_overwrite_fresher_information():
    cfg = LinkConfig(delay=3)
    env = make_env("debris", "centralized", B=1, K_p=1, link={"model": "ideal", "delay": 3}, backend="torch")
    obs = torch.zeros(1, 1, 5, 144, dtype=torch.uint8)
    obs[0, 0, 1] = 1  # AoI 1 everywhere: fresher than the block's 3
    obs[0, 0, 1, :8] = 9  # ... except the first eight cells
    cells = torch.arange(16)[None]
    here = env.grid.cell_id(env.pos)[:, None]
    receive_late(obs[:, 0, 0], obs[:, 0, 1], cells, torch.full((1, 16), 2, dtype=torch.uint8), cfg.delay, here)
    assert (obs[0, 0, 1, :8] == 3).all() and (obs[0, 0, 0, :8] == 2).all()
    assert (obs[0, 0, 1, 8:16] == 1).all() and (obs[0, 0, 0, 8:16] == 0).all()


@pytest.mark.parametrize("aoi, overwritten", [(2, False), (3, True), (4, True)])
def test_a_delayed_block_arriving_at_aoi_d_wins_against_information_as_old(aoi, overwritten):
    """The boundary of "no more recent" (AoI >= d): the robot's own cell AoI d - 1 keeps its belief,
    AoI d and d + 1 take the delayed block's value with AoI d."""
    d = 3
    env = make_env("debris", "centralized", B=1, K_p=1, link={"model": "ideal", "delay": d}, backend="torch")
    obs = torch.zeros(1, 1, 5, 144, dtype=torch.uint8)
    obs[0, 0, 1] = aoi
    receive_late(obs[:, 0, 0], obs[:, 0, 1], torch.arange(16)[None], torch.full((1, 16), 2, dtype=torch.uint8), d,
                 env.grid.cell_id(env.pos)[:, None])
    assert (obs[0, 0, 0, :16] == (2 if overwritten else 0)).all()
    assert (obs[0, 0, 1, :16] == (d if overwritten else aoi)).all()
    assert (obs[0, 0, 1, 16:] == aoi).all() and (obs[0, 0, 0, 16:] == 0).all()  # cells not in the block


def test_gilbert_elliott_starts_in_the_bad_state_with_its_stationary_probability():
    """Each episode's chain starts from its stationary law: bad with probability π = p_gb / (p_gb + p_bg)."""
    cfg = LinkConfig(**GE)  # π = 0.2: a start drawn with 1 - π would read 0.8
    B = 20_000
    link = Link(cfg, B, 16, "cpu")
    link.reset(torch.arange(B), torch.Generator().manual_seed(0))
    share = link.bad.float().mean().item()
    assert abs(share - cfg.stationary_bad) < 4 * math.sqrt(0.2 * 0.8 / B), share
    rows = torch.arange(0, B, 2)  # a partial reset redraws only its rows
    link.bad[:] = True
    link.reset(rows, torch.Generator().manual_seed(1))
    assert link.bad[1::2].all() and abs(link.bad[rows].float().mean().item() - 0.2) < 0.02


def test_a_collision_is_decided_before_the_link():
    """DJCC with every buoy transmitting: every slot collides, so nothing reaches the link."""
    env = make_env("debris", "distributed", B=8, K_p=1, link={"model": "erasure", "p": 0.5}, backend="torch")
    td = env.reset()
    for _ in range(5):
        _, td = do_step(env, td, robot=[2], sensors=torch.ones(8, 9, dtype=torch.long))
    ep = td["episode"]
    assert (ep["collisions"] == 5).all() and (ep["deliveries"] == 0).all() and (ep["lost"] == 0).all()


@pytest.mark.parametrize("key,value,match", [
    ("p", 1.5, "env.link.p=1.5"), ("p_gb", -0.1, "env.link.p_gb=-0.1"), ("loss_bad", float("nan"), "env.link.loss_bad"),
    ("delay", -1, "env.link.delay=-1"), ("delay", 101, "env.link.delay=101"), ("model", "fading", "env.link.model"),
])
def test_invalid_link_values_are_rejected_naming_the_key(key, value, match):
    with pytest.raises(ValueError, match=match):
        make_env("debris", "centralized", link={"model": "erasure", key: value} if key != "model" else {key: value})


def test_the_oracle_channel_takes_only_the_ideal_link():
    with pytest.raises(ValueError, match="env.link.model='erasure'.*oracle"):
        make_env("debris", "oracle", link=ERASURE)


def test_unknown_link_keys_are_rejected():
    with pytest.raises(ValueError, match=r"unknown env.link key\(s\) \['loss'\]"):
        make_env("debris", "centralized", link={"model": "erasure", "loss": 0.2})


def test_the_fused_step_refuses_a_link_and_auto_takes_the_tensor_step():
    with pytest.raises(ValueError, match="env.link's ideal link"):
        make_env("debris", "centralized", link=ERASURE, backend="fused")
    assert make_env("debris", "centralized", link=ERASURE).backend == "torch"
    assert make_env("debris", "centralized", link={"model": "ideal", "delay": 0}).backend == "fused"


def test_the_link_counters_reach_the_evaluation():
    from cppomdp_rl.envs import EnvConfig
    from cppomdp_rl.senders import make_sender
    from cppomdp_rl.training.evaluation import evaluate

    # p = 0.2, not 0.5: a rate of lost where one of kept was counted (1 - p) must fail
    cfg = EnvConfig.from_kwargs(task="debris", channel="centralized", link={"model": "erasure", "p": 0.2, "delay": 1})
    out = evaluate(cfg, "oracle", make_sender("closest", cfg, seed=0), 64, 32, seed=1, backend="auto")
    assert out["link_deliveries"] > 300 and 0.1 < out["link_loss_rate"] < 0.3, out["link_loss_rate"]
    assert out["link_delayed"] == out["link_deliveries"] - out["link_lost"]


@pytest.mark.e2e
def test_a_run_over_a_lossy_delayed_link_trains_and_reports_it(smoke_run):
    run_dir, result = smoke_run("cjcc_debris", "link=gilbert_elliott", "env.link.delay=2", "figures=false")
    ev = result["evaluation"]
    assert result["config"]["env"]["link"]["model"] == "gilbert_elliott" and ev["link_deliveries"] > 0
    assert ev["link_lost"] + ev["link_delayed"] == ev["link_deliveries"]  # every block not lost is late
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir / "tensorboard"))
    acc.Reload()
    assert {"r1_robot/link_loss_rate", "r1_robot/link_delayed_rate"} <= set(acc.Tags()["scalars"])
