"""The round scheduler, the freezing of the group that does not train, and the sensors' semi-MDP
reward (SensorDecisionEnv) against a slot-by-slot replay of the same episodes."""

from __future__ import annotations

import pytest
import torch
from _pipeline import smoke_cfg

from cppomdp_rl.envs import CPPOMDPEnv, EnvConfig
from cppomdp_rl.envs.sensor_decision_env import SensorDecisionEnv
from cppomdp_rl.senders import Aloha, ClosestBlock
from cppomdp_rl.training.rounds import Phase, phases_of, schedule
from cppomdp_rl.training.trainer import Trainer


# ----------------------------------------------------------------------------- schedule
def test_schedule_jcc_two_rounds():
    got = schedule(True, n_rounds=2, robot_episodes=100, sensor_episodes=50)
    assert got == [
        Phase(0, 1, "robot", 100, "heuristic"),  # round 1: the predetermined sender
        Phase(1, 1, "sensors", 50, "learned"),
        Phase(2, 2, "robot", 100, "learned"),
        Phase(3, 2, "sensors", 50, "learned"),
        Phase(4, 3, "robot", 100, "learned"),  # the final robot phase
    ]
    assert [p.tag for p in got] == ["r1_robot", "r1_sensors", "r2_robot", "r2_sensors", "r3_robot"]


@pytest.mark.parametrize("n_rounds", [1, 3])
def test_schedule_jcc_length_and_alternation(n_rounds):
    got = schedule(True, n_rounds, 7, 3)
    assert len(got) == 2 * n_rounds + 1
    assert [p.index for p in got] == list(range(len(got)))
    assert [p.group for p in got] == ["robot", "sensors"] * n_rounds + ["robot"]
    assert [p.episodes for p in got] == [7, 3] * n_rounds + [7]
    assert got[-1].round == n_rounds + 1


def test_schedule_final_robot_phase_has_its_own_episodes():
    got = schedule(True, 1, robot_episodes=100, sensor_episodes=50, final_robot_episodes=30)
    assert [(p.group, p.episodes) for p in got] == [("robot", 100), ("sensors", 50), ("robot", 30)]
    assert schedule(False, 1, 100, 50, final_robot_episodes=30) == [Phase(0, 1, "robot", 100, "heuristic")]


def test_phases_of_reads_the_budget():
    cfg = smoke_cfg("cjcc_debris", "budget.final_robot_episodes=7")
    assert [p.episodes for p in phases_of(cfg)] == [cfg.budget.robot_episodes, cfg.budget.sensor_episodes, 7]


def test_schedule_nc_is_one_robot_phase():
    assert schedule(False, n_rounds=2, robot_episodes=100, sensor_episodes=50) == [
        Phase(0, 1, "robot", 100, "heuristic")]


# ----------------------------------------------------------------------------- freezing
def params(learner) -> dict[str, torch.Tensor]:
    """Online and target networks of a group."""
    return {k: v.detach().clone() for k, v in learner.loss.state_dict().items() if torch.is_tensor(v)}


def same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.e2e
@pytest.mark.parametrize("experiment", ["cjcc_muling", "djcc_debris"])
def test_only_the_phase_group_changes(experiment, tmp_path, monkeypatch):
    cfg = smoke_cfg(experiment, "figures=false")
    trainer = Trainer(cfg, tmp_path)
    log = []
    original = Trainer.run_phase

    def run_phase(self, phase):
        before = {g: (params(l), l.grad_steps) for g, l in self.learners.items()}
        original(self, phase)
        after = {g: (params(l), l.grad_steps) for g, l in self.learners.items()}
        log.append((phase, before, after))

    monkeypatch.setattr(Trainer, "run_phase", run_phase)
    trainer.run()

    assert [p.group for p, _, _ in log] == ["robot", "sensors", "robot"]
    for phase, before, after in log:
        for group in ("robot", "sensors"):
            (p0, g0), (p1, g1) = before[group], after[group]
            if group == phase.group:
                assert g1 > g0, f"{phase.tag}: {group} took no gradient step"
                assert not same(p0, p1), f"{phase.tag}: the training group's parameters did not change"
            else:
                assert g1 == g0, f"{phase.tag}: frozen {group} took gradient steps"
                assert same(p0, p1), f"{phase.tag}: frozen {group} parameters changed"

    # Round 1's robot phase uses the predetermined sender; later robot phases the learned sensors.
    first = trainer.sender_for(trainer.phases[0], seed=0)
    if cfg.strategy.name == "cjcc":
        assert isinstance(first, ClosestBlock)
    else:
        assert isinstance(first, Aloha) and first.p == pytest.approx(1 / cfg.env.G)
    later = trainer.sender_for(trainer.phases[2], seed=0)  # the learned sensors, on comm-slot grids only
    assert later.sender is trainer.learners["sensors"].greedy


@pytest.mark.e2e
@pytest.mark.parametrize("progress", [False, True])
def test_without_the_bar_a_line_per_checkpoint(progress, tmp_path, capsys, monkeypatch):
    """Studies and background runs have no progress bar: each checkpoint prints where its phase
    stands, and the last line of each phase reports its episodes and wall time as recorded."""
    cfg = smoke_cfg("cjcc_muling", "figures=false", f"progress={str(progress).lower()}")
    trainer = Trainer(cfg, tmp_path)
    saves, original = [], Trainer.save

    def save(self, phase_start=False):
        saves.append(phase_start)
        original(self, phase_start=phase_start)

    monkeypatch.setattr(Trainer, "save", save)
    trainer.run()
    lines = [line for line in capsys.readouterr().out.splitlines() if " episodes, " in line]
    if progress:
        assert lines == []
        return
    assert len(lines) == saves.count(False) > len(trainer.phases)  # smoke: every chunk is >= 5 % of its phase
    ends = [line for line in lines if ", phase done" in line]
    assert [line.split(":")[0] for line in ends] == [p.tag for p in trainer.phases]
    for phase, line in zip(trainer.phases, ends):
        rec = trainer.records[phase.index]
        assert line.startswith(f"{phase.tag}: {rec['episodes']} / {phase.episodes} episodes, "
                               f"{rec['wall_s'] / 60:.1f} min, phase done; N_step mean ")
    assert all("min left" in line for line in lines if line not in ends)


@pytest.mark.e2e
def test_without_the_bar_short_chunks_print_a_line_every_5_percent(tmp_path, capsys):
    """A checkpoint after every episode would print a line each; the log keeps one per 5 % of a
    phase (at most 20) and the phase's last, and each line still reports the episodes so far."""
    cfg = smoke_cfg("oc_muling", "figures=false", "progress=false", "budget.robot_episodes=60",
                    "budget.checkpoint_every=1")
    trainer = Trainer(cfg, tmp_path)
    trainer.run()
    lines = [line for line in capsys.readouterr().out.splitlines() if " episodes, " in line]
    done = [int(line.split(": ")[1].split(" / ")[0]) for line in lines]
    assert 2 <= len(lines) <= 21 and lines[-1].split(", ")[-1].startswith("phase done")
    assert all(b - a >= 3 for a, b in zip(done[:-2], done[1:-1]))  # 5 % of 60 episodes between lines
    assert done == sorted(done) and done[-1] == trainer.records[0]["episodes"]


@pytest.mark.e2e
def test_sensor_phase_has_its_own_collector_shape(tmp_path, monkeypatch):
    """budget.sensor_num_envs / sensor_frames_per_env shape the sensor phase's collector only."""
    cfg = smoke_cfg("cjcc_muling", "figures=false", "budget.sensor_num_envs=3", "budget.sensor_frames_per_env=5")
    grids = {"robot": set(), "sensors": set()}
    original = Trainer.run_chunk

    def run_chunk(self, phase, learner, chunk, target, bar):
        made = []
        init = CPPOMDPEnv.__init__

        def spy(env, *args, **kwargs):
            init(env, *args, **kwargs)
            made.append(env.B)

        monkeypatch.setattr(CPPOMDPEnv, "__init__", spy)
        try:
            return original(self, phase, learner, chunk, target, bar)
        finally:
            monkeypatch.setattr(CPPOMDPEnv, "__init__", init)
            grids[phase.group].update(made)

    monkeypatch.setattr(Trainer, "run_chunk", run_chunk)
    trainer = Trainer(cfg, tmp_path)
    trainer.run()
    assert grids == {"robot": {cfg.budget.num_envs}, "sensors": {3}}
    steps = {r["tag"]: r["env_steps"] for r in trainer.records}
    assert steps["r1_sensors"] > 0 and steps["r1_sensors"] % 15 == 0, steps  # batches of 3 grids x 5 decisions
    assert steps["r1_robot"] % (cfg.budget.num_envs * cfg.budget.frames_per_env) == 0, steps


# ----------------------------------------------------------------------------- sensor reward
class RecordingRobot:
    """Random moves from its own generator; remembers every action it took."""

    def __init__(self, seed: int):
        self.g = torch.Generator().manual_seed(seed)
        self.actions: list[torch.Tensor] = []

    def __call__(self, td):
        a = torch.randint(4, td.batch_size, generator=self.g)
        self.actions.append(a.clone())
        td.set(("robot", "action"), a)
        return td


@pytest.mark.parametrize("task,channel", [("muling", "distributed"), ("debris", "distributed"),
                                          ("debris", "centralized")])
def test_sensor_reward_is_window_sum_or_minus_eta(task, channel):
    B, seed, eta = 16, 3, 0.7
    cfg = EnvConfig(task=task, channel=channel, eta=eta)
    K_p, G = cfg.K_p, cfg.n_sensors
    robot = RecordingRobot(seed=11)
    sde = SensorDecisionEnv(CPPOMDPEnv(cfg, num_envs=B, seed=seed), robot)
    twin = CPPOMDPEnv(cfg, num_envs=B, seed=seed)  # replayed slot by slot with the same actions
    td, ttd = sde.reset(), twin.reset()
    assert torch.equal(td.get(("sensors", "observation")), ttd.get(("sensors", "observation")))
    g = torch.Generator().manual_seed(5)
    n_collider = n_paid = 0
    for _ in range(cfg.K // K_p):
        live = ~twin.done.clone()
        assert torch.equal(twin.k[live] % K_p, torch.zeros_like(twin.k[live]))  # decisions at comm slots
        if channel == "distributed":
            a = (torch.rand(B, G, generator=g) < 0.25).long()
        else:
            a = torch.randint(cfg.C, (B, G), generator=g)
        td.set(("sensors", "action"), a)
        robot.actions.clear()
        nxt = sde.step(td).get("next")
        assert 1 <= len(robot.actions) <= K_p

        window = torch.zeros(B)
        for move in robot.actions:
            ttd.set(("robot", "action"), move)
            ttd.set(("sensors", "action"), a)
            ttd = twin.step(ttd).get("next")
            window += ttd.get(("robot", "reward")).squeeze(-1)
        if channel == "distributed":
            talking = a == 1
            collider = talking & (talking.sum(-1, keepdim=True) >= 2) & live[:, None]
        else:
            collider = torch.zeros(B, G, dtype=torch.bool)
        expected = torch.where(collider, -eta, window[:, None].expand(B, G))
        expected = torch.where(live[:, None], expected, 0.0)  # finished grids stay frozen

        reward = nxt.get(("sensors", "reward"))
        assert reward.shape == (B, G, 1)
        torch.testing.assert_close(reward.squeeze(-1), expected, rtol=0, atol=1e-5)
        # The next decision sees the world after the whole window.
        assert torch.equal(nxt.get(("sensors", "observation")), ttd.get(("sensors", "observation")))
        assert torch.equal(nxt.get("slot"), ttd.get("slot"))
        assert torch.equal(nxt.get("done"), ttd.get("done"))
        n_collider += int(collider.sum())
        n_paid += int(((expected != 0) & ~collider).sum())
        td = nxt
        if bool(twin.done.all()):
            break
    assert n_paid > 0, "no window earned a robot reward: the test checked nothing"
    if channel == "distributed":
        assert n_collider > 0, "no collision happened: the -eta branch was not checked"
    assert bool(twin.done.all())
    assert sde.slots == int(twin.k.sum())  # live robot slots, for the throughput records
