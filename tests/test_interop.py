"""The env's faces for other stacks (cppomdp_rl/interop/): each passes its stack's own checker, and
plays the batched env's own trajectories. Optional dependencies (`pip install -e .[interop]`,
which `make test-all` installs): without them these tests are skipped."""

from __future__ import annotations

import json
import numpy as np
import pytest
import torch
from tensordict.nn import TensorDictModuleBase, TensorDictSequential

pytest.importorskip("gymnasium")
pytest.importorskip("pettingzoo")
pytest.importorskip("stable_baselines3")

from _helpers import TASK_CHANNELS  # noqa: E402
from cppomdp_rl.envs import CPPOMDPEnv, EnvConfig  # noqa: E402
from cppomdp_rl.interop.gymnasium_env import RobotEnv  # noqa: E402
from cppomdp_rl.interop.pettingzoo_env import CPPOMDPParallelEnv  # noqa: E402
from cppomdp_rl.interop.sb3_vec_env import CPPOMDPVecEnv  # noqa: E402
from cppomdp_rl.senders import make_sender  # noqa: E402

SETTINGS = [dict(task=task, channel=channel) for task, channel in TASK_CHANNELS]  # both tasks, every channel
SENDER = {"distributed": "aloha", "centralized": "closest", "oracle": "silent"}


class Fixed(TensorDictModuleBase):
    """A robot that plays a given move sequence on every grid, for comparing trajectories."""

    in_keys, out_keys = [("robot", "observation")], [("robot", "action")]

    def __init__(self, moves):
        super().__init__()
        self.moves, self.t = moves, 0

    def forward(self, td):
        td.set(("robot", "action"), torch.full(td.batch_size, self.moves[self.t % len(self.moves)]))
        self.t += 1
        return td


def batched_rewards(kw: dict, moves: list[int], seed: int, num_envs: int, slots: int) -> np.ndarray:
    """[slots, num_envs] robot rewards of the batched env with the same sender and moves."""
    cfg = EnvConfig(**kw)
    env = CPPOMDPEnv(cfg, num_envs=num_envs, seed=seed)
    policy = TensorDictSequential(Fixed(moves), make_sender(SENDER[kw["channel"]], cfg, seed=seed))
    td, out = env.reset(), []
    for _ in range(slots):
        policy(td)
        step, td = env.step_and_maybe_reset(td)
        out.append(step.get(("next", "robot", "reward")).reshape(-1).numpy())
    return np.stack(out)


@pytest.mark.parametrize("kw", SETTINGS, ids=lambda kw: f"{kw['task']}-{kw['channel']}")
def test_the_robot_env_passes_gymnasiums_and_sb3s_checkers(kw):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    check_env(RobotEnv(sender=SENDER[kw["channel"]], **kw), skip_render_check=True)
    sb3_check_env(RobotEnv(sender=SENDER[kw["channel"]], **kw), warn=False)


def test_the_robot_env_plays_the_batched_envs_episodes():
    kw, moves = dict(task="muling", channel="centralized"), [0, 1, 1, 2, 3, 0, 0]
    env = RobotEnv(sender="closest", **kw)
    env.reset(seed=5)
    rewards, ends = [], 0
    for t in range(250):  # past the end of the first episodes: reset() then plays the grid's next one
        _, r, terminated, truncated, info = env.step(moves[t % len(moves)])
        rewards.append(r)
        if terminated or truncated:
            assert set(info) == {"n_step", "success"}
            ends += 1
            env.reset()
    assert ends >= 2
    np.testing.assert_array_equal(np.asarray(rewards, np.float32), batched_rewards(kw, moves, 5, 1, 250)[:, 0])


def test_a_sender_that_does_not_fit_the_channel_is_refused_naming_it():
    with pytest.raises(ValueError, match="aloha"):
        RobotEnv(sender="aloha", task="muling", channel="centralized")
    with pytest.raises(ValueError, match="env.K_p"):
        RobotEnv(sender="closest", K_p=0)


def test_the_vec_env_steps_every_grid_at_once_as_the_batched_env_does():
    from stable_baselines3.common.vec_env import VecMonitor

    kw, moves, B = dict(task="debris", channel="distributed"), [0, 0, 1, 3, 0], 6
    venv = VecMonitor(CPPOMDPVecEnv(num_envs=B, sender="aloha", seed=2, **kw))
    assert venv.reset().shape == (B, 4, 12, 12)
    rewards, returns, running, episodes = [], [], np.zeros(B), 0
    for t in range(220):
        obs, r, done, infos = venv.step(np.full(B, moves[t % len(moves)]))
        rewards.append(r)
        running += r
        for i in np.flatnonzero(done):  # VecMonitor reads the episode's return and length
            assert infos[i]["episode"]["r"] == pytest.approx(running[i], rel=1e-5)
            assert infos[i]["episode"]["l"] == infos[i]["n_step"]
            assert infos[i]["terminal_observation"].shape == obs[i].shape
            running[i], episodes = 0.0, episodes + 1
    assert episodes >= B
    np.testing.assert_array_equal(np.stack(rewards), batched_rewards(kw, moves, 2, B, 220))


def test_sb3s_dqn_learns_on_the_vec_env():
    from stable_baselines3 import DQN

    venv = CPPOMDPVecEnv(num_envs=4, sender="closest", task="debris", channel="centralized")
    model = DQN("MlpPolicy", venv, learning_starts=32, buffer_size=500, train_freq=4, seed=0).learn(200)
    assert model.num_timesteps >= 200 and model._n_updates > 0


@pytest.mark.parametrize("kw", SETTINGS, ids=lambda kw: f"{kw['task']}-{kw['channel']}")
def test_the_parallel_env_passes_pettingzoos_api_and_seed_tests(kw):
    from pettingzoo.test import parallel_api_test, parallel_seed_test

    env = CPPOMDPParallelEnv(**kw)
    assert env.possible_agents == ["robot", *(f"sensor_{g}" for g in range(EnvConfig(**kw).n_sensors))]
    parallel_api_test(env, num_cycles=300)
    parallel_seed_test(lambda: CPPOMDPParallelEnv(**kw))


def test_the_parallel_env_counts_the_sensors_actions_on_communication_slots_only():
    env = CPPOMDPParallelEnv(task="debris", channel="distributed")
    obs, infos = env.reset(seed=1)
    slots = []
    while env.agents:
        comm = infos["sensor_0"]["comm_slot"]
        obs, rewards, term, trunc, infos = env.step({a: 1 if a != "robot" else 0 for a in env.agents})
        slots.append(comm)
        if comm:  # all nine buoys transmit: a collision, −η for every one of them
            assert all(rewards[f"sensor_{g}"] < 0 for g in range(9))
    K_p = EnvConfig().K_p
    assert slots[:2 * K_p] == [k % K_p == 0 for k in range(2 * K_p)]


def test_the_robot_faces_play_a_finished_runs_learned_sender():
    from gymnasium.utils.env_checker import check_env

    from cppomdp_rl.training.load import load_run

    run = "experiments/results/reproduce/cjcc_muling_s0"  # a committed CJCC run, greedy weights kept
    env = RobotEnv.from_run(run)
    cfg, _, senders = load_run(run)
    assert env.cfg == cfg.env
    check_env(RobotEnv.from_run(run), skip_render_check=True)
    env.reset(seed=3)
    learned, closest, differs = env._sender, make_sender("closest", env.cfg), 0
    for t in range(60):  # the sensor side is the run's network: on some slots it is not the closest block
        with torch.no_grad():
            chosen = learned(env._td.clone()).get(("sensors", "action"))
        differs += int(not torch.equal(chosen, closest(env._td.clone()).get(("sensors", "action"))))
        env.step(t % 4)
    assert differs > 0
    venv = CPPOMDPVecEnv.from_run(run, num_envs=4)
    assert venv.reset().shape == (4, 4, 12, 12) and venv.cfg == cfg.env
    with pytest.raises(ValueError, match="n_robots"):
        RobotEnv.from_run("experiments/results/team/cc_muling_2robots_s0")


def test_the_sb3_reference_takes_the_runs_learner_settings():
    from _pipeline import smoke_cfg

    from cppomdp_rl.interop.sb3_reference import reference_config

    cfg = smoke_cfg("cc_muling", "robot.lr=0.002", "robot.tau=0.05", "robot.updates_per_batch=2")
    kw, b = reference_config(cfg), cfg.budget
    assert (kw["learning_rate"], kw["tau"], kw["gradient_steps"]) == (0.002, 0.05, 2)
    assert kw["train_freq"] == (b.frames_per_env, "step")
    assert kw["target_update_interval"] == b.num_envs * b.frames_per_env // 2  # one soft update a gradient step
    hard_cfg = smoke_cfg("cc_muling", "robot.target_update=hard", "robot.hard_update_period=7")
    hard, per_update = reference_config(hard_cfg), b.num_envs * b.frames_per_env // hard_cfg.robot.updates_per_batch
    assert hard["tau"] == 1.0 and hard["target_update_interval"] == 7 * per_update
    with pytest.raises(ValueError, match="dueling"):
        reference_config(smoke_cfg("cc_muling", "robot.dueling=true"))


def test_sb3s_dqn_trains_in_a_runs_world_and_is_evaluated_as_the_run_is(smoke_run):
    pytest.importorskip("sb3_contrib")
    from cppomdp_rl.cli.evaluate import EvaluateConfig, run
    from cppomdp_rl.interop.sb3_reference import SB3Robot, train_reference

    run_dir, _ = smoke_run("oc_muling")
    cfg, model, episodes = train_reference(run_dir, "sb3_dqn", train_seed=1)
    assert episodes >= cfg.budget.robot_episodes  # stopped at the run's episode count (a batch of grids ends at once)
    assert episodes < cfg.budget.robot_episodes + cfg.budget.num_envs
    env = CPPOMDPEnv(cfg.env, num_envs=8, seed=3)
    td = SB3Robot(model)(env.reset())
    q = model.q_net(td.get(("robot", "observation")).float())
    assert torch.equal(td.get(("robot", "action")), q.argmax(-1))  # greedy on SB3's own Q-network
    res = run(EvaluateConfig(run_dir=str(run_dir), robot="sb3_qrdqn", n_test=16, num_envs=8, run_test_grids=True))
    assert res["episodes"] == 16
    same = run(EvaluateConfig(run_dir=str(run_dir), n_test=cfg.budget.n_test, num_envs=cfg.budget.eval_envs,
                              run_test_grids=True))
    assert same["n_step_all"] == np.load(run_dir / "n_step_test.npy").tolist()  # the run's test grids: its figures


def test_the_sb3_reference_is_refused_where_it_does_not_fit(smoke_run):
    from cppomdp_rl.cli.evaluate import EvaluateConfig, run
    from cppomdp_rl.interop.sb3_reference import train_reference

    with pytest.raises(ValueError, match="robot='sb3_dqn' needs run_dir"):
        run(EvaluateConfig(robot="sb3_dqn"))
    with pytest.raises(ValueError, match="run_test_grids=True needs run_dir"):
        run(EvaluateConfig(run_test_grids=True))
    with pytest.raises(ValueError, match="cjcc_muling: the SB3 reference trains a robot alone"):
        train_reference(smoke_run("cjcc_muling")[0], "sb3_dqn", 0)


def test_vec_env_bench_pairs_the_two_faces_and_refuses_a_bad_setting_before_any_work(tmp_path):
    from cppomdp_rl.bench.vec_env import main as bench

    out = tmp_path / "vec.json"
    bench(["--settings", "muling:centralized:closest", "--sizes", "8", "--seconds", "0.02", "--repeats", "3",
           "--out", str(out)])
    (row,) = json.loads(out.read_text())["rows"]
    assert {len(w) for w in row["windows"].values()} == {3} and row["B"] == 8
    assert row["native_slots_per_s"] == sorted(row["windows"]["native"])[1] > 0
    assert row["vec_env_fraction"] == row["vec_env_slots_per_s"] / row["native_slots_per_s"]
    bad = tmp_path / "bad.json"
    with pytest.raises(ValueError, match="task:channel:sender"):
        bench(["--settings", "muling:centralized", "--out", str(bad)])
    with pytest.raises(ValueError, match="'oracle'"):  # the closest block on a channel without blocks
        bench(["--settings", "muling:oracle:closest", "--out", str(bad)])
    assert not bad.exists()
